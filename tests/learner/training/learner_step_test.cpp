// The learner step on a real (small) agent and replay buffer: no update before learning starts
// or before the replay holds a minibatch, updates_per_transition updates after, and a loss
// history that keeps only its window.
#include <gtest/gtest.h>

#include <random>

#include "learner/config/network_shape.h"
#include "learner/training/learner_step.h"

namespace sam::learner {
namespace {

sim::Observation Constant(float value) { return {4, 96, 96, std::vector<float>(4 * 96 * 96, value)}; }

DqnSettings SmallNetworkOnCpu() {
  DqnSettings settings;
  settings.network = MakeNetworkShape("small", NetworkHead::kDenseActionMap, 4, 1);
  settings.device = "cpu";
  return settings;
}

TEST(LearnerStep, UpdatesFollowTheScheduleAndTheLossHistoryKeepsItsWindow) {
  LearnerConfig config;
  config.learning_starts = 2;
  config.batch_size = 2;
  config.updates_per_transition = 2;
  DqnAgent agent(SmallNetworkOnCpu());
  ReplayBuffer replay(16, {4, 96, 96}, 1);
  LearnerStep learner(agent, replay, config, /*loss_window=*/3);
  std::mt19937_64 rng(1);
  FrameId current = replay.AddFrame(Constant(0.0f));
  std::vector<double> losses;
  for (int t = 0; t < 5; ++t) {
    const FrameId next = replay.AddFrame(Constant(0.125f * (t + 1)));
    replay.Push({current, 100 + t, 1.0f, 1.0f, next});
    replay.ReleaseFrame(current);
    current = next;
    const std::vector<TrainStepStats>& updates = learner.Learn(t, rng);
    EXPECT_EQ(updates.size(), t < config.learning_starts ? 0u : 2u) << "transition " << t;
    for (const TrainStepStats& stats : updates) losses.push_back(stats.loss);
  }
  ASSERT_EQ(losses.size(), 6u);
  EXPECT_EQ(learner.RecentLosses(), std::vector<double>(losses.end() - 3, losses.end()));
}

TEST(LearnerStep, NoUpdateUntilTheReplayHoldsAMinibatch) {
  LearnerConfig config;
  config.learning_starts = 0;
  config.batch_size = 3;
  DqnAgent agent(SmallNetworkOnCpu());
  ReplayBuffer replay(16, {4, 96, 96}, 1);
  LearnerStep learner(agent, replay, config);
  std::mt19937_64 rng(1);
  const FrameId frame = replay.AddFrame(Constant(0.5f));
  replay.Push({frame, 7, 0.0f, 1.0f, kNoFrame});
  EXPECT_TRUE(learner.Learn(0, rng).empty());
  EXPECT_TRUE(learner.RecentLosses().empty());
}

}  // namespace
}  // namespace sam::learner
