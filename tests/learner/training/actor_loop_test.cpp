// The actor loop shared by training and evaluation, on fake instances and a fake Q function:
// one batched forward pass per round over the observations the slots hold, exploration draws
// in command order, no epsilon draw without a policy, and a pause when no instance answered.
#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "learner/training/actor_loop.h"
#include "tests/learner/vector_env/fake_environment.h"

namespace sam::learner {
namespace {

using Kind = SlotCommand::Kind;

// Its best action is (slot + steps) % 4, read from the fake observation {slot, seed, steps, _}.
class FakeQFunction : public QFunction {
 public:
  std::vector<float> QValues(const float* states, int count) override {
    ++calls;
    batch_sizes.push_back(count);
    std::vector<float> q(static_cast<std::size_t>(count) * 4, 0.0f);
    for (int i = 0; i < count; ++i) {
      const float* state = states + static_cast<std::ptrdiff_t>(i) * 4;
      seen.emplace_back(state, state + 4);
      q[i * 4 + BestAction(state)] = 1.0f;
    }
    return q;
  }
  int num_actions() const override { return 4; }
  static int BestAction(const float* state) { return (static_cast<int>(state[0]) + static_cast<int>(state[2])) % 4; }

  int calls = 0;
  std::vector<int> batch_sizes;
  std::vector<std::vector<float>> seen;
};

std::vector<SlotCommand> Steps(std::initializer_list<int> slots) {
  std::vector<SlotCommand> commands;
  for (int slot : slots) commands.push_back({slot, Kind::kStep, 0, 0});
  return commands;
}

TEST(ActorLoop, GreedyActionsComeFromOneBatchedForwardPassOverTheHeldObservations) {
  testing::FakeWorld world;
  auto env = testing::MakeFakeVectorEnv(world, 3);
  env->Run({{0, Kind::kReset, 0, 10}, {1, Kind::kReset, 0, 11}, {2, Kind::kReset, 0, 12}});
  env->Run({{1, Kind::kStep, 0, 0}});  // slot 1 is a step ahead
  FakeQFunction policy;
  ActorLoop actor(*env, &policy);
  std::mt19937_64 rng(3);
  std::vector<std::vector<float>> observed;
  std::vector<SlotCommand> commands = {{2, Kind::kStep, 0, 0}, {0, Kind::kReset, 0, 20}, {1, Kind::kStep, 0, 0}};
  const std::vector<SlotOutcome> outcomes =
      actor.Act(commands, 0.0, rng, [&](const SlotCommand& command, const sim::Observation& state, const float* q) {
        observed.push_back(state.data);
        EXPECT_EQ(q[command.action], 1.0f);
      });
  EXPECT_EQ(policy.calls, 1);
  EXPECT_EQ(policy.batch_sizes, std::vector<int>{2});
  ASSERT_EQ(policy.seen.size(), 2u);
  EXPECT_EQ(policy.seen[0], (std::vector<float>{2, 12, 0, -1}));
  EXPECT_EQ(policy.seen[1], (std::vector<float>{1, 11, 1, 0}));
  EXPECT_EQ(observed, policy.seen) << "the observer sees the states the actions were chosen on";
  EXPECT_EQ(commands[0].action, 2);  // (2 + 0) % 4
  EXPECT_EQ(commands[2].action, 2);  // (1 + 1) % 4
  ASSERT_EQ(outcomes.size(), 3u);
  EXPECT_EQ(outcomes[1].kind, Kind::kReset);
  EXPECT_EQ(env->observation(2).data, (std::vector<float>{2, 12, 1, 2}));
  EXPECT_EQ(env->observation(0).data, (std::vector<float>{0, 20, 0, -1}));
}

TEST(ActorLoop, ExplorationDrawsFollowTheCommandOrder) {
  testing::FakeWorld world;
  auto env = testing::MakeFakeVectorEnv(world, 4);
  env->Run({{0, Kind::kReset, 0, 1}, {1, Kind::kReset, 0, 2}, {2, Kind::kReset, 0, 3}, {3, Kind::kReset, 0, 4}});
  FakeQFunction policy;
  ActorLoop actor(*env, &policy);
  const double epsilon = 0.5;
  std::mt19937_64 rng(11), expected_rng(11);
  for (int round = 0; round < 20; ++round) {
    std::vector<SlotCommand> commands = Steps({3, 1, 0, 2});
    std::vector<int> expected;
    for (const SlotCommand& command : commands) {
      if (std::uniform_real_distribution<double>(0.0, 1.0)(expected_rng) < epsilon) {
        expected.push_back(std::uniform_int_distribution<int>(0, 3)(expected_rng));
      } else {
        expected.push_back(FakeQFunction::BestAction(env->observation(command.slot).data.data()));
      }
    }
    actor.Act(commands, epsilon, rng);
    for (std::size_t k = 0; k < commands.size(); ++k) EXPECT_EQ(commands[k].action, expected[k]) << round << " " << k;
  }
  EXPECT_EQ(rng, expected_rng);
  EXPECT_GT(policy.calls, 0);
}

TEST(ActorLoop, WithoutAPolicyEveryActionIsRandomAndNoEpsilonIsDrawn) {
  testing::FakeWorld world;
  auto env = testing::MakeFakeVectorEnv(world, 2);
  env->Run({{0, Kind::kReset, 0, 1}, {1, Kind::kReset, 0, 2}});
  ActorLoop actor(*env, nullptr);
  std::mt19937_64 rng(5), expected_rng(5);
  std::vector<SlotCommand> commands = Steps({0, 1});
  actor.Act(commands, 0.0, rng);
  for (const SlotCommand& command : commands) {
    EXPECT_EQ(command.action, std::uniform_int_distribution<int>(0, 3)(expected_rng));
  }
  EXPECT_EQ(rng, expected_rng);
}

TEST(ActorLoop, ARoundInWhichNoInstanceAnsweredPauses) {
  testing::FakeWorld world;
  auto env = testing::MakeFakeVectorEnv(world, 1);
  env->Run({{0, Kind::kReset, 0, 1}});
  world.lose_step_of_slot = 0;
  ActorLoop actor(*env, nullptr);
  std::mt19937_64 rng(1);
  std::vector<SlotCommand> commands = Steps({0});
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(actor.Act(commands, 1.0, rng)[0].ok);
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(100));
}

}  // namespace
}  // namespace sam::learner
