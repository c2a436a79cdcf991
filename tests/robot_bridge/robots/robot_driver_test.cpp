#include "robot_bridge/robots/robot_driver.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

namespace sam::bridge {
namespace {

class RecordingDriver : public RobotDriver {
 public:
  RecordingDriver() : RobotDriver("recorder", RobotLimits{.max_wheel_speed_m_per_s = 0.1}) {}
  std::vector<WheelSpeeds> sent;
  int stops = 0;
  std::size_t sent_before_stop = 0;

 protected:
  void SendWheelSpeeds(const WheelSpeeds& speeds) override { sent.push_back(speeds); }
  void SendStop() override {
    ++stops;
    sent_before_stop = sent.size();
  }
};

TEST(RobotDriverTest, ClampsEachWheelToTheLimit) {
  RecordingDriver driver;
  EXPECT_TRUE(driver.SetWheelSpeeds(0.5, -0.5));
  EXPECT_TRUE(driver.SetWheelSpeeds(0.05, -0.02));
  EXPECT_TRUE(driver.SetWheelSpeeds(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()));
  ASSERT_EQ(driver.sent.size(), 3u);
  EXPECT_EQ(driver.sent[0], (WheelSpeeds{0.1, -0.1}));
  EXPECT_EQ(driver.sent[1], (WheelSpeeds{0.05, -0.02}));
  EXPECT_EQ(driver.sent[2], (WheelSpeeds{0.0, 0.0}));
}

TEST(RobotDriverTest, StopLogsItsCauseAndLatchesUntilResume) {
  std::ostringstream log;
  auto logger = std::make_shared<spdlog::logger>("capture", std::make_shared<spdlog::sinks::ostream_sink_mt>(log));
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(logger);

  RecordingDriver driver;
  driver.Stop("poses older than 0.5 s");
  spdlog::set_default_logger(previous);
  EXPECT_NE(log.str().find("robot 'recorder': stopping the wheels: poses older than 0.5 s"), std::string::npos)
      << log.str();
  EXPECT_EQ(driver.stops, 1);
  EXPECT_TRUE(driver.stopped());
  EXPECT_FALSE(driver.SetWheelSpeeds(0.05, 0.05));
  EXPECT_TRUE(driver.sent.empty());
  driver.Resume();
  EXPECT_FALSE(driver.stopped());
  EXPECT_TRUE(driver.SetWheelSpeeds(0.05, 0.05));
  EXPECT_EQ(driver.sent.size(), 1u);
}

TEST(RobotDriverTest, AStopFromAnotherThreadIsNotUndoneByTheControlLoop) {
  RecordingDriver driver;
  std::atomic<bool> stopped = false;
  std::thread control_loop([&] {
    for (int i = 0; i < 100000 && !(stopped && i % 100 == 0 && driver.stopped()); ++i)
      driver.SetWheelSpeeds(0.05, 0.05);
    for (int i = 0; i < 1000; ++i) driver.SetWheelSpeeds(0.05, 0.05);  // a loop that has not seen the stop
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  driver.Stop("SIGTERM");
  stopped = true;
  control_loop.join();
  EXPECT_EQ(driver.stops, 1);
  EXPECT_EQ(driver.sent.size(), driver.sent_before_stop);  // nothing sent after the stop
}

}  // namespace
}  // namespace sam::bridge
