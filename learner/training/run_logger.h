// What a training run writes as it goes, besides checkpoints: episodes.csv (one row per
// finished or lost episode) and the per-episode TensorBoard scalars; steps.csv and the
// TensorBoard train/ scalars every log_freq_steps transitions (means of the updates since the
// previous row); the Q-map picture (TensorBoard visualization/ and q_map_latest.png).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "learner/outputs/metrics_log.h"
#include "learner/outputs/q_map_picture.h"
#include "learner/outputs/tensorboard_writer.h"
#include "learner/q_networks/dqn_agent.h"
#include "learner/replay/training_state.h"

namespace sam::learner {

class RunLogger {
 public:
  using Clock = std::chrono::steady_clock;

  // `resumed`: the checkpoint's state on resume (rows the logs hold beyond it are dropped, so
  // that each table reads as one run), else null. `run_start`: wall_s counts from there.
  RunLogger(const std::filesystem::path& out, const TrainingState* resumed, Clock::time_point run_start);

  // steps_per_s of the first steps row counts from here.
  void StartTiming(std::int64_t timestep);
  void AddUpdates(const std::vector<TrainStepStats>& updates);
  // `lost`: cut short by a lost instance; the `episode` column is then the number of finished
  // episodes so far.
  void EpisodeRow(const TrainingState& state, const SlotState& slot, bool lost);
  // A finished episode: its row and its TensorBoard scalars.
  void EpisodeFinished(const TrainingState& state, const SlotState& slot);
  void StepsRow(const TrainingState& state, double epsilon);
  void QMapPicture(const Picture& picture, std::int64_t timestep);
  // The mean loss of the last steps row that had updates (NaN before the first).
  double last_loss() const { return last_loss_; }
  void Flush();

 private:
  // Running mean between two rows.
  struct Meter {
    double sum = 0.0;
    int count = 0;
    void Add(double v) {
      sum += v;
      ++count;
    }
    double Mean() const;
    void Reset() {
      sum = 0.0;
      count = 0;
    }
  };

  std::filesystem::path out_;
  std::unique_ptr<CsvLog> episodes_csv_, steps_csv_;
  std::unique_ptr<TensorBoardWriter> train_tb_, visual_tb_;
  Meter loss_, td_error_, q_min_, q_max_, grad_norm_;
  double last_loss_;
  Clock::time_point run_start_, last_row_time_;
  std::int64_t last_row_timestep_ = 0;
};

}  // namespace sam::learner
