#include "learner/training/learner_step.h"

#include <chrono>

namespace sam::learner {

LearnerStep::LearnerStep(DqnAgent& agent, ReplayBuffer& replay, const LearnerConfig& config, std::size_t loss_window)
    : agent_(agent), replay_(replay), config_(config), loss_window_(loss_window) {}

const std::vector<TrainStepStats>& LearnerStep::Learn(std::int64_t transition, std::mt19937_64& replay_rng) {
  stats_.clear();
  if (transition >= config_.learning_starts && replay_.size() >= config_.batch_size) {
    using Clock = std::chrono::steady_clock;
    for (int u = 0; u < config_.updates_per_transition; ++u) {
      const auto start = Clock::now();
      replay_.Sample(config_.batch_size, replay_rng, &batch_);
      const auto sampled = Clock::now();
      stats_.push_back(agent_.TrainStep(batch_));
      sampling_s_ += std::chrono::duration<double>(sampled - start).count();
      updating_s_ += std::chrono::duration<double>(Clock::now() - sampled).count();
      losses_.push_back(stats_.back().loss);
      if (losses_.size() > loss_window_) losses_.pop_front();
    }
  }
  if ((transition + 1) % config_.target_update_freq == 0) agent_.CopyOnlineToTarget();
  return stats_;
}

}  // namespace sam::learner
