// The live progress line of a training run on stderr: phase, transitions, rate, ETA, epsilon,
// loss, episodes, cubes per episode. Rewritten in place on a terminal, one line per second
// otherwise.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <utility>

#include "learner/config/learner_config.h"
#include "learner/replay/training_state.h"

namespace sam::learner {

// "1h02m03s"; "?" for a negative or non-finite duration.
std::string FormatDuration(double seconds);

class ProgressLine {
 public:
  explicit ProgressLine(const LearnerConfig& config);
  // At most once a second unless `force`.
  void Show(bool force, const TrainingState& state, double epsilon, double last_loss);

 private:
  using Clock = std::chrono::steady_clock;
  std::int64_t learning_starts_;
  std::int64_t total_;
  Clock::time_point last_shown_;
  std::deque<std::pair<Clock::time_point, std::int64_t>> samples_;  // (when, timestep), last 30 s
};

}  // namespace sam::learner
