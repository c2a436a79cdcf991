// The server's log: one line per instance created and closed, one per failed call, and a
// periodic throughput line.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include "tests/server/captured_log.h"
#include "tests/server/test_server.h"
#include "tests/server/test_time.h"

namespace sam::testing {
namespace {

TEST(EnvServerLogging, OneLinePerInstanceAndErrorAndAPeriodicThroughputLine) {
  CapturedLog log;
  TestTime time;
  auto options = TestServerOptions();
  options.stats_interval = std::chrono::milliseconds(100);
  options.service.now = time.now();
  auto server = StartServer(options);
  auto client = ClientFor(*server);
  {
    client::RemoteEnvironment env(client, {"SmallEmpty", {}, 1});
    env.Reset(1);
    env.Step(4000);
    EXPECT_EQ(CodeOf([&] { env.Step(-5); }), client::RpcCode::kInvalidArgument);
    for (int period = 1; period <= 2; ++period) {
      time.Advance(options.stats_interval);
      ASSERT_TRUE(PollUntil([&] { return log.CountContaining("throughput: ") >= period; })) << "period " << period;
    }
  }
  server->Shutdown();
  EXPECT_EQ(log.CountContaining("created env-"), 1);
  EXPECT_EQ(log.CountContaining("closed env-"), 1);
  EXPECT_EQ(log.CountContaining("INVALID_ARGUMENT: action -5"), 1);
  EXPECT_GE(log.CountContaining("throughput: "), 2);
  EXPECT_GE(log.CountContaining("steps/s"), 2);
}

}  // namespace
}  // namespace sam::testing
