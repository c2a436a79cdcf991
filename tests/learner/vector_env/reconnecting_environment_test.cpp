// The reconnect-with-backoff wrapper of remote instances, on fakes: a lost instance is dropped,
// nothing is attempted before the jittered delay, the delay doubles while the server stays
// away and starts again once it answers, an attempt that hangs does not hold the slot, and errors
// that retrying cannot cure pass through.
// Time is the test's own: it moves a millisecond at a time, so the delays are checked exactly.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>

#include "learner/vector_env/reconnecting_environment.h"
#include "learner/vector_env/server_connection.h"
#include "learner/vector_env/vector_env.h"
#include "tests/learner/vector_env/fake_environment.h"

namespace sam::learner {
namespace {

using testing::FakeEnvironment;
using testing::FakeWorld;
using Clock = SteadyClock;

struct Fixture {
  FakeWorld world;
  int attempts = 0;
  Clock::time_point now{};
  ReconnectingEnvironment env{std::make_unique<FakeEnvironment>(world, 0),
                              [this]() -> std::unique_ptr<sim::EnvironmentInterface> {
                                ++attempts;
                                if (world.server_down) {
                                  throw client::EnvClientError(client::RpcCode::kUnavailable, "Create", "fake:1",
                                                               "gone");
                                }
                                return std::make_unique<FakeEnvironment>(world, 0);
                              },
                              "fake:1",
                              0,
                              42,
                              [this] { return now; }};

  // Resets each millisecond until the wrapper attempts to reconnect; how long that took.
  std::chrono::milliseconds TimeUntilNextAttempt() {
    const Clock::time_point start = now;
    const int before = attempts;
    while (attempts == before) {
      try {
        env.Reset(1);
      } catch (const InstanceLostError&) {
      }
      if (attempts == before) now += std::chrono::milliseconds(1);
    }
    return std::chrono::duration_cast<std::chrono::milliseconds>(now - start);
  }
};

TEST(ReconnectingEnvironment, ALostInstanceIsRetriedAfterADelayThatDoublesUntilTheServerAnswers) {
  Fixture f;
  EXPECT_EQ(f.env.spec().num_actions, 4);
  f.env.Reset(1);
  f.world.server_down = true;
  EXPECT_THROW(f.env.Step(0), InstanceLostError);
  try {
    f.env.Step(0);
    FAIL() << "a step while lost";
  } catch (const InstanceLostError& error) {
    EXPECT_STREQ(error.what(), "instance lost; reset the slot first");
  }
  try {
    f.env.Reset(1);
    FAIL() << "a reset before the delay";
  } catch (const InstanceLostError& error) {
    EXPECT_STREQ(error.what(), "waiting to reconnect to fake:1");
  }
  EXPECT_EQ(f.attempts, 0);
  // Delays are drawn from [d/2, d] with d = 250, 500, 1000, 1000 ms (the server stays away).
  const auto first = f.TimeUntilNextAttempt();
  EXPECT_GE(first.count(), kFirstRetryDelay.count() / 2);
  EXPECT_LE(first.count(), kFirstRetryDelay.count());
  const auto second = f.TimeUntilNextAttempt();
  EXPECT_GE(second.count(), kFirstRetryDelay.count());
  EXPECT_LE(second.count(), 2 * kFirstRetryDelay.count());
  const auto third = f.TimeUntilNextAttempt();
  EXPECT_GE(third.count(), 2 * kFirstRetryDelay.count());
  EXPECT_LE(third.count(), kMaxRetryDelay.count());
  const auto fourth = f.TimeUntilNextAttempt();
  EXPECT_GE(fourth.count(), kMaxRetryDelay.count() / 2);
  EXPECT_LE(fourth.count(), kMaxRetryDelay.count()) << "the delay stops growing at kMaxRetryDelay";
  // The server is back: the next attempt reconnects, and the delay starts again from the first.
  f.world.server_down = false;
  f.TimeUntilNextAttempt();
  EXPECT_EQ(f.env.Reset(3).data, (std::vector<float>{0, 3, 0, -1}));
  EXPECT_EQ(f.env.Step(2).info.reward, 2.0);
  f.world.server_down = true;
  EXPECT_THROW(f.env.Step(0), InstanceLostError);
  const auto after_recovery = f.TimeUntilNextAttempt();
  EXPECT_LE(after_recovery.count(), kFirstRetryDelay.count()) << "the delay starts again from the first";
}

TEST(ReconnectingEnvironment, AnAttemptThatHangsGivesTheSlotBackAndALaterResetTakesItsResult) {
  // An attempt blocks until the test releases it, as connecting to an address nobody answers takes
  // the whole connect deadline: Reset must give the slot back meanwhile (were it to wait, this test
  // would never end), start no second attempt, and take the instance once the attempt is done.
  FakeWorld world;
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<int> attempts{0};
  Clock::time_point now{};
  ReconnectingEnvironment env(
      std::make_unique<FakeEnvironment>(world, 0),
      [&]() -> std::unique_ptr<sim::EnvironmentInterface> {
        ++attempts;
        released.wait();
        return std::make_unique<FakeEnvironment>(world, 0);
      },
      "fake:1", 0, 42, [&] { return now; });
  env.Reset(1);
  world.server_down = true;
  EXPECT_THROW(env.Step(0), InstanceLostError);
  world.server_down = false;
  now += kMaxRetryDelay;
  for (int call = 0; call < 3; ++call) {
    try {
      env.Reset(1);
      FAIL() << "a reset while the attempt hangs";
    } catch (const InstanceLostError& error) {
      EXPECT_STREQ(error.what(), "reconnecting to fake:1");
    }
  }
  EXPECT_EQ(attempts.load(), 1) << "one attempt at a time";
  release.set_value();
  const sim::Observation* observation = nullptr;
  while (observation == nullptr) {
    try {
      observation = &env.Reset(3);
    } catch (const InstanceLostError&) {
    }
  }
  EXPECT_EQ(observation->data, (std::vector<float>{0, 3, 0, -1}));
  EXPECT_EQ(attempts.load(), 1);
}

TEST(ReconnectingEnvironment, ABadActionIsABugAndKeepsTheInstance) {
  Fixture f;
  f.env.Reset(1);
  EXPECT_THROW(f.env.Step(99), client::EnvClientError);
  EXPECT_EQ(f.env.Step(1).info.steps, 1) << "the instance was kept";
  EXPECT_EQ(f.attempts, 0);
}

TEST(ReconnectingEnvironment, ARefusedTokenIsNotRetried) {
  FakeWorld world;
  class Refusing : public FakeEnvironment {
   public:
    using FakeEnvironment::FakeEnvironment;
    const sim::Observation& Reset(std::optional<std::uint64_t>) override {
      throw client::EnvClientError(client::RpcCode::kUnauthenticated, "Reset", "fake:1", "bad token");
    }
  };
  int attempts = 0;
  ReconnectingEnvironment env(
      std::make_unique<Refusing>(world, 0),
      [&]() -> std::unique_ptr<sim::EnvironmentInterface> {
        ++attempts;
        return std::make_unique<Refusing>(world, 0);
      },
      "fake:1", 0, 1);
  EXPECT_THROW(env.Reset(1), client::EnvClientError);
  EXPECT_THROW(env.Reset(1), client::EnvClientError) << "still there, still refused: not lost";
  EXPECT_EQ(attempts, 0);
}

}  // namespace
}  // namespace sam::learner
