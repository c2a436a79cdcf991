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

}  // namespace
}  // namespace sam::testing
