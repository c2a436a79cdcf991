// The server's log: one line per instance created and closed, one per failed call, and a
// periodic throughput line.
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <thread>

#include "tests/server/test_server.h"

namespace sam::testing {
namespace {

class CapturedLog {
 public:
  CapturedLog() : sink_(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(1000)), previous_(spdlog::default_logger()) {
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("captured", sink_));
    spdlog::set_level(spdlog::level::info);
  }
  ~CapturedLog() { spdlog::set_default_logger(previous_); }
  int CountContaining(const std::string& text) const {
    int count = 0;
    for (const std::string& line : sink_->last_formatted()) count += line.find(text) != std::string::npos;
    return count;
  }

 private:
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink_;
  std::shared_ptr<spdlog::logger> previous_;
};

TEST(EnvServerLogging, OneLinePerInstanceAndErrorAndAPeriodicThroughputLine) {
  CapturedLog log;
  auto options = TestServerOptions();
  options.stats_interval = std::chrono::milliseconds(100);
  auto server = StartServer(options);
  auto client = ClientFor(*server);
  {
    client::RemoteEnvironment env(client, {"SmallEmpty", {}, 1});
    env.Reset(1);
    env.Step(4000);
    EXPECT_EQ(CodeOf([&] { env.Step(-5); }), client::RpcCode::kInvalidArgument);
    std::this_thread::sleep_for(std::chrono::milliseconds(350));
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
