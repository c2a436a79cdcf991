// Shutdown while clients step: every step the server ran reaches its client (no in-flight
// step is cut off), later calls are refused, and the instances are closed.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "tests/server/test_server.h"

namespace sam::testing {
namespace {

TEST(EnvServerShutdown, StepsInFlightFinishAndLaterCallsAreRefused) {
  auto server = StartServer();
  std::atomic<int> steps_answered{0};
  std::atomic<int> unexpected_errors{0};
  std::vector<std::thread> steppers;
  for (int k = 0; k < 3; ++k) {
    steppers.emplace_back([&, k] {
      auto client = ClientFor(*server);
      try {
        const auto created = client->CreateEnv({"SmallEmpty", {}, static_cast<std::uint64_t>(k)});
        client->Reset(created.env_id, static_cast<std::uint64_t>(k));
        for (;;) {
          const bool done = client->Step(created.env_id, 3000 + 100 * k).info.done;
          ++steps_answered;
          if (done) client->Reset(created.env_id);
        }
      } catch (const client::EnvClientError& error) {
        const auto code = error.code();
        if (code != client::RpcCode::kUnavailable && code != client::RpcCode::kCancelled &&
            code != client::RpcCode::kNotFound) {
          ++unexpected_errors;
          ADD_FAILURE() << error.what();
        }
      }
    });
  }
  while (steps_answered < 15) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  server->Shutdown();
  for (auto& thread : steppers) thread.join();
  EXPECT_EQ(unexpected_errors, 0);
  // Each step the simulation took was answered (resets after done are not counted as steps).
  EXPECT_EQ(static_cast<std::uint64_t>(steps_answered.load()), server->service().steps_total());
  EXPECT_EQ(server->service().instances_in_use(), 0);
}

TEST(EnvServerShutdown, ShutdownKeepsItsBoundWhileTheLongestStepsRun) {
  auto options = TestServerOptions();
  options.abandon_timeout = std::chrono::milliseconds(1500);
  auto server = StartServer(options);
  // The most expensive rooms a client may ask for: each step takes a few hundred ms here.
  const client::EnvRequest biggest{"LargeColumns",
                                   {{"room_length", "20"}, {"room_width", "20"}, {"num_cubes", "200"}},
                                   1};
  std::atomic<int> answered{0};
  std::atomic<int> unexpected{0};
  std::vector<std::thread> steppers;
  for (int k = 0; k < 2; ++k) {
    steppers.emplace_back([&, k] {
      auto client = ClientFor(*server);
      try {
        client::RemoteEnvironment env(client, biggest);
        env.Reset(static_cast<std::uint64_t>(k));
        for (int action = 0;; action = (action + 4321) % 9216) {
          if (env.Step(action).info.done) env.Reset();
          ++answered;
        }
      } catch (const client::EnvClientError& error) {
        if (error.code() != client::RpcCode::kUnavailable && error.code() != client::RpcCode::kCancelled) {
          ++unexpected;
          ADD_FAILURE() << error.what();
        }
      }
    });
  }
  while (answered < 2) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // steps in flight
  const auto start = std::chrono::steady_clock::now();
  server->Shutdown(std::chrono::milliseconds(1));
  const double shutdown_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (auto& thread : steppers) thread.join();
  EXPECT_EQ(unexpected, 0);
  // 1 ms of grace, then the running steps are abandoned at their next physics step; what is
  // left of a step (its maps and paths) is bounded by the config limits.
  EXPECT_LT(shutdown_s, 2.0);
  EXPECT_EQ(server->service().instances_in_use(), 0);
}

}  // namespace
}  // namespace sam::testing
