// The learning half of each stored transition: once `learning_starts` transitions are stored
// and the replay holds a minibatch, `updates_per_transition` double-DQN updates on minibatches
// drawn with the run's replay generator; the target network copied every `target_update_freq`
// transitions. It keeps the losses of the last kLossWindow updates only: a fixed window rather
// than running statistics, because a resumed run is checked loss for loss against an
// uninterrupted one, and a window bounds the memory of a long run (80 KB) while keeping that.
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "learner/config/learner_config.h"
#include "learner/q_networks/dqn_agent.h"
#include "learner/replay/replay_buffer.h"

namespace sam::learner {

inline constexpr std::size_t kLossWindow = 10000;

class LearnerStep {
 public:
  LearnerStep(DqnAgent& agent, ReplayBuffer& replay, const LearnerConfig& config,
              std::size_t loss_window = kLossWindow);

  // After the transition with index `transition` (0-based) was stored: the updates it is due
  // (their statistics, in order; none before learning starts), then the target copy when
  // transition + 1 is a multiple of target_update_freq.
  const std::vector<TrainStepStats>& Learn(std::int64_t transition, std::mt19937_64& replay_rng);

  // The last `loss_window` updates' losses of this process, oldest first.
  std::vector<double> RecentLosses() const { return {losses_.begin(), losses_.end()}; }

  // Wall time this process spent drawing and decoding minibatches, and in the updates themselves.
  double sampling_s() const { return sampling_s_; }
  double updating_s() const { return updating_s_; }

 private:
  DqnAgent& agent_;
  ReplayBuffer& replay_;
  const LearnerConfig& config_;
  TransitionBatch batch_;
  std::vector<TrainStepStats> stats_;
  std::size_t loss_window_;
  std::deque<double> losses_;
  double sampling_s_ = 0.0;
  double updating_s_ = 0.0;
};

}  // namespace sam::learner
