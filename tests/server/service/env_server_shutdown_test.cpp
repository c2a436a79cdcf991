// Shutdown while clients step: every step the server ran reaches its client (no in-flight
// step is cut off), later calls are refused, and the instances are closed.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "tests/server/test_server.h"
#include "tests/server/test_time.h"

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
  EXPECT_TRUE(PollUntil([&] { return steps_answered >= 15; }));
  server->Shutdown();
  for (auto& thread : steppers) thread.join();
  EXPECT_EQ(unexpected_errors, 0);
  // Each step the simulation took was answered (resets after done are not counted as steps).
  EXPECT_EQ(static_cast<std::uint64_t>(steps_answered.load()), server->service().steps_total());
  EXPECT_EQ(server->service().instances_in_use(), 0);
}

// Steps that would outlast the grace are abandoned at their next physics step: their clients are
// told so, and the server reports that all work stopped within its abandon timeout.
TEST(EnvServerShutdown, StepsPastTheGraceAreAbandonedAtTheirNextPhysicsStep) {
  auto options = TestServerOptions();
  options.abandon_timeout = std::chrono::milliseconds(1500);
  auto server = StartServer(options);
  // The most expensive rooms a client may ask for: each step takes a few hundred ms here.
  const client::EnvRequest biggest{"LargeColumns",
                                   {{"room_length", "20"}, {"room_width", "20"}, {"num_cubes", "200"}},
                                   1};
  std::atomic<int> answered{0};
  std::atomic<int> told_abandoned{0};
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
        if (error.server_message().find("abandoned") != std::string::npos) ++told_abandoned;
      }
    });
  }
  EXPECT_TRUE(PollUntil([&] { return answered >= 2 && server->service().work_running() == 2; }))
      << "both clients stepping";
  const service::EnvServer::ShutdownReport report = server->Shutdown(std::chrono::milliseconds(1));
  for (auto& thread : steppers) thread.join();
  EXPECT_EQ(unexpected, 0);
  EXPECT_FALSE(report.finished_within_grace);
  EXPECT_TRUE(report.abandoned_running_work);
  EXPECT_TRUE(report.stopped_after_abandoning);
  EXPECT_GE(told_abandoned, 1) << "a step in flight was cut short, not run to its end";
  EXPECT_EQ(server->service().instances_in_use(), 0);
}

}  // namespace
}  // namespace sam::testing
