// The one vector env over sim::EnvironmentInterface, on fake instances: outcomes in command
// order, observations kept in the slots, lost instances as ok = false, bugs propagated, every
// instance made, used and destroyed on its own slot's thread; and with the reconnecting
// wrapper, a lost slot that comes back on its next reset while the others run on.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <thread>

#include "learner/vector_env/reconnecting_environment.h"
#include "learner/vector_env/vector_env.h"
#include "tests/learner/vector_env/fake_environment.h"
#include "tests/server/test_time.h"

namespace sam::learner {
namespace {

using testing::FakeEnvironment;
using testing::FakeWorld;
using Kind = SlotCommand::Kind;

TEST(VectorEnv, OutcomesComeBackInCommandOrderAndObservationsStayInTheirSlots) {
  FakeWorld world;
  auto env = testing::MakeFakeVectorEnv(world, 3);
  EXPECT_EQ(env->size(), 3);
  EXPECT_EQ(env->spec().num_actions, 4);
  EXPECT_EQ(env->Describe(), "fakes");
  const std::vector<SlotOutcome> resets =
      env->Run({{2, Kind::kReset, 0, 20}, {0, Kind::kReset, 0, 10}, {1, Kind::kReset, 0, 11}});
  ASSERT_EQ(resets.size(), 3u);
  EXPECT_EQ(resets[0].slot, 2);
  EXPECT_EQ(resets[1].slot, 0);
  EXPECT_EQ(resets[2].slot, 1);
  for (const SlotOutcome& outcome : resets) {
    EXPECT_TRUE(outcome.ok);
    EXPECT_EQ(outcome.kind, Kind::kReset);
  }
  EXPECT_EQ(env->observation(2).data, (std::vector<float>{2, 20, 0, -1}));
  // Only slot 1 steps: the others keep their observations.
  const std::vector<SlotOutcome> steps = env->Run({{1, Kind::kStep, 3, 0}});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_TRUE(steps[0].ok);
  EXPECT_EQ(steps[0].info.reward, 3.0);
  EXPECT_EQ(steps[0].info.steps, 1);
  EXPECT_EQ(env->observation(1).data, (std::vector<float>{1, 11, 1, 3}));
  EXPECT_EQ(env->observation(0).data, (std::vector<float>{0, 10, 0, -1}));
  EXPECT_EQ(env->observation(2).data, (std::vector<float>{2, 20, 0, -1}));
  EXPECT_FALSE(env->Scene(0).has_value()) << "a fake is not an in-process simulation";
}

TEST(VectorEnv, ALostInstanceGivesOkFalseAndTheOthersRunOn) {
  FakeWorld world;
  auto env = testing::MakeFakeVectorEnv(world, 2);
  env->Run({{0, Kind::kReset, 0, 1}, {1, Kind::kReset, 0, 2}});
  world.lose_step_of_slot = 0;
  const std::vector<SlotOutcome> outcomes = env->Run({{0, Kind::kStep, 1, 0}, {1, Kind::kStep, 2, 0}});
  EXPECT_FALSE(outcomes[0].ok);
  EXPECT_EQ(outcomes[0].error, "slot 0 lost");
  EXPECT_TRUE(outcomes[1].ok);
  EXPECT_EQ(env->observation(1).data, (std::vector<float>{1, 2, 1, 2}));
}

TEST(VectorEnv, AnyOtherExceptionIsABugAndPropagatesAfterEverySlotFinished) {
  FakeWorld world;
  auto env = testing::MakeFakeVectorEnv(world, 2);
  env->Run({{0, Kind::kReset, 0, 1}, {1, Kind::kReset, 0, 2}});
  world.fail_step_of_slot = 0;
  EXPECT_THROW(env->Run({{0, Kind::kStep, 1, 0}, {1, Kind::kStep, 2, 0}}), std::logic_error);
  const std::vector<std::string> calls = world.Calls();
  EXPECT_NE(std::find(calls.begin(), calls.end(), "step 1 action 2"), calls.end()) << "slot 1 still ran";
}

TEST(VectorEnv, EachInstanceIsMadeUsedAndDestroyedOnItsOwnSlotsThread) {
  FakeWorld world;
  {
    auto env = testing::MakeFakeVectorEnv(world, 3);
    for (int round = 0; round < 3; ++round) {
      env->Run({{0, Kind::kReset, 0, 1}, {1, Kind::kReset, 0, 2}, {2, Kind::kReset, 0, 3}});
      env->Run({{2, Kind::kStep, 0, 0}, {0, Kind::kStep, 1, 0}});
    }
  }
  std::map<int, std::thread::id> thread_of_slot;
  for (const auto& [slot, thread] : world.threads) {
    const auto [it, first] = thread_of_slot.emplace(slot, thread);
    EXPECT_EQ(it->second, thread) << "slot " << slot;
  }
  ASSERT_EQ(thread_of_slot.size(), 3u);
  EXPECT_NE(thread_of_slot[0], thread_of_slot[1]);
  EXPECT_NE(thread_of_slot[0], std::this_thread::get_id());
  const std::vector<std::string> calls = world.Calls();
  for (const char* destroyed : {"destroy 0", "destroy 1", "destroy 2"}) {
    EXPECT_EQ(std::count(calls.begin(), calls.end(), destroyed), 1) << destroyed;
  }
}

TEST(VectorEnv, AFailedCreationDestroysTheInstancesMadeAndRethrowsTheLowestSlots) {
  FakeWorld world;
  auto make = [&world](int slot) -> std::unique_ptr<sim::EnvironmentInterface> {
    if (slot == 1 || slot == 3) throw std::runtime_error("slot " + std::to_string(slot) + " cannot be made");
    return std::make_unique<FakeEnvironment>(world, slot);
  };
  try {
    VectorEnv env(4, make, "fails");
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "slot 1 cannot be made");
  }
  const std::vector<std::string> calls = world.Calls();
  EXPECT_EQ(std::count(calls.begin(), calls.end(), "destroy 0"), 1);
  EXPECT_EQ(std::count(calls.begin(), calls.end(), "destroy 2"), 1);
  for (const auto& [slot, thread] : world.threads) EXPECT_NE(thread, std::this_thread::get_id());
}

TEST(VectorEnv, ALostRemoteSlotReconnectsOnItsNextResetWhileTheOthersRunOn) {
  FakeWorld world;
  FakeWorld lost_world;  // slot 0's server, which dies
  int reconnections = 0;
  sam::testing::TestTime time;  // the slots' time, moved by the test
  const SteadyNow now = time.now();
  VectorEnv env(
      2,
      [&](int slot) -> std::unique_ptr<sim::EnvironmentInterface> {
        FakeWorld& home = slot == 0 ? lost_world : world;
        auto reconnect = [&home, &reconnections, slot]() -> std::unique_ptr<sim::EnvironmentInterface> {
          if (home.server_down) throw client::EnvClientError(client::RpcCode::kUnavailable, "Create", "fake:1", "gone");
          ++reconnections;
          return std::make_unique<FakeEnvironment>(home, slot);
        };
        return std::make_unique<ReconnectingEnvironment>(std::make_unique<FakeEnvironment>(home, slot), reconnect,
                                                         "fake:1", slot, 7, now);
      },
      "1 server(s) x 2 instance(s)");
  ASSERT_TRUE(env.Run({{0, Kind::kReset, 0, 1}, {1, Kind::kReset, 0, 2}})[0].ok);
  lost_world.server_down = true;
  std::vector<SlotOutcome> outcomes = env.Run({{0, Kind::kStep, 1, 0}, {1, Kind::kStep, 1, 0}});
  EXPECT_FALSE(outcomes[0].ok);
  EXPECT_NE(outcomes[0].error.find("UNAVAILABLE"), std::string::npos) << outcomes[0].error;
  EXPECT_TRUE(outcomes[1].ok);
  // Before the delay: no attempt; the server back: the next reset after the delay reconnects.
  outcomes = env.Run({{0, Kind::kReset, 0, 1}, {1, Kind::kStep, 2, 0}});
  EXPECT_FALSE(outcomes[0].ok);
  EXPECT_EQ(outcomes[0].error, "waiting to reconnect to fake:1");
  EXPECT_TRUE(outcomes[1].ok);
  lost_world.server_down = false;
  time.Advance(kFirstRetryDelay);
  outcomes = env.Run({{0, Kind::kReset, 0, 5}});
  EXPECT_TRUE(outcomes[0].ok) << outcomes[0].error;
  EXPECT_EQ(reconnections, 1);
  EXPECT_EQ(env.observation(0).data, (std::vector<float>{0, 5, 0, -1}));
}

}  // namespace
}  // namespace sam::learner
