#include "learner/training/run_logger.h"

#include <cmath>
#include <string>

namespace sam::learner {

double RunLogger::Meter::Mean() const { return count ? sum / count : std::nan(""); }

RunLogger::RunLogger(const std::filesystem::path& out, const TrainingState* resumed, Clock::time_point run_start)
    : out_(out), last_loss_(std::nan("")), run_start_(run_start), last_row_time_(run_start) {
  const std::int64_t keep = resumed ? resumed->timestep : -1;
  // One row per finished or lost episode, so the checkpoint's counts say how many to keep.
  episodes_csv_ = std::make_unique<CsvLog>((out_ / "episodes.csv").string(),
                                           std::vector<std::string>{"timestep", "episode", "cubes", "reward",
                                                                    "distance_m", "steps", "wall_s", "lost"},
                                           keep, resumed ? resumed->episodes + resumed->lost_episodes : -1);
  steps_csv_ = std::make_unique<CsvLog>((out_ / "steps.csv").string(),
                                        std::vector<std::string>{"timestep", "episodes", "epsilon", "loss", "td_error",
                                                                 "q_min", "q_max", "grad_norm", "steps_per_s",
                                                                 "cubes_per_episode_recent"},
                                        keep);
  train_tb_ = std::make_unique<TensorBoardWriter>((out_ / "tensorboard" / "train").string());
  visual_tb_ = std::make_unique<TensorBoardWriter>((out_ / "tensorboard" / "visualization").string());
}

void RunLogger::StartTiming(std::int64_t timestep) {
  last_row_time_ = Clock::now();
  last_row_timestep_ = timestep;
}

void RunLogger::AddUpdates(const std::vector<TrainStepStats>& updates) {
  for (const TrainStepStats& stats : updates) {
    loss_.Add(stats.loss);
    td_error_.Add(stats.td_error_mean);
    q_min_.Add(stats.q_min);
    q_max_.Add(stats.q_max);
    grad_norm_.Add(stats.grad_norm);
  }
}

void RunLogger::EpisodeRow(const TrainingState& state, const SlotState& slot, bool lost) {
  const double wall_s = std::chrono::duration<double>(Clock::now() - run_start_).count();
  episodes_csv_->Row({static_cast<double>(state.timestep), static_cast<double>(state.episodes),
                      static_cast<double>(slot.episode_cubes), slot.episode_reward, slot.episode_distance_m,
                      static_cast<double>(slot.episode_steps), wall_s, lost ? 1.0 : 0.0});
  episodes_csv_->Flush();
}

void RunLogger::EpisodeFinished(const TrainingState& state, const SlotState& slot) {
  EpisodeRow(state, slot, false);
  train_tb_->AddScalar("cumulative_cubes", slot.episode_cubes, state.timestep);
  train_tb_->AddScalar("cumulative_distance", slot.episode_distance_m, state.timestep);
  train_tb_->AddScalar("cumulative_reward", slot.episode_reward, state.timestep);
  train_tb_->AddScalar("episodes", static_cast<double>(state.episodes), state.timestep);
  train_tb_->Flush();
}

void RunLogger::StepsRow(const TrainingState& state, double epsilon) {
  const auto now = Clock::now();
  const double dt = std::chrono::duration<double>(now - last_row_time_).count();
  const double steps_per_s = dt > 0 ? (state.timestep - last_row_timestep_) / dt : 0.0;
  last_row_time_ = now;
  last_row_timestep_ = state.timestep;
  steps_csv_->Row({static_cast<double>(state.timestep), static_cast<double>(state.episodes), epsilon, loss_.Mean(),
                   td_error_.Mean(), q_min_.Mean(), q_max_.Mean(), grad_norm_.Mean(), steps_per_s,
                   MeanRecentCubes(state)});
  steps_csv_->Flush();
  const std::int64_t t = state.timestep;
  if (loss_.count) {
    train_tb_->AddScalar("loss", loss_.Mean(), t);
    train_tb_->AddScalar("td_error", td_error_.Mean(), t);
    train_tb_->AddScalar("q_value_min", q_min_.Mean(), t);
    train_tb_->AddScalar("q_value_max", q_max_.Mean(), t);
    train_tb_->AddScalar("grad_norm", grad_norm_.Mean(), t);
    last_loss_ = loss_.Mean();
  }
  train_tb_->AddScalar("epsilon", epsilon, t);
  train_tb_->AddScalar("steps_per_s", steps_per_s, t);
  for (Meter* meter : {&loss_, &td_error_, &q_min_, &q_max_, &grad_norm_}) meter->Reset();
}

void RunLogger::QMapPicture(const Picture& picture, std::int64_t timestep) {
  visual_tb_->AddPngImage("output", picture.png, picture.height, picture.width, picture.channels, timestep);
  visual_tb_->Flush();
  WritePicture(picture, (out_ / "q_map_latest.png").string());
}

void RunLogger::Flush() {
  train_tb_->Flush();
  visual_tb_->Flush();
}

}  // namespace sam::learner
