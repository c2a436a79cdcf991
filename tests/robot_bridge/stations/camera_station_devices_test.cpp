// A real station's devices with a camera that stalls: the watchdog stops the wheels once a read
// has waited the pose timeout, and the read then fails; frames are stamped with the station's clock.
#include "robot_bridge/stations/camera_station_devices.h"

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "robot_bridge/vision/vision_errors.h"

namespace sam::bridge {
namespace {

using SteadyClock = std::chrono::steady_clock;

// Frames at once, except the reads listed, which wait first.
class StallingCamera final : public CameraSource {
 public:
  StallingCamera(int stalled_read, std::chrono::milliseconds stall) : stalled_read_(stalled_read), stall_(stall) {}
  std::optional<CameraFrame> Read() override {
    if (++reads_ == stalled_read_) std::this_thread::sleep_for(stall_);
    return CameraFrame{cv::Mat(4, 4, CV_8UC3, cv::Scalar(0, 0, 0)), 123.0};
  }
  std::string Describe() const override { return "stalling test camera"; }

 private:
  int reads_ = 0;
  const int stalled_read_;
  const std::chrono::milliseconds stall_;
};

class StopRecordingRobot final : public RobotDriver {
 public:
  StopRecordingRobot() : RobotDriver("recording robot", RobotLimits{}) {}
  std::optional<SteadyClock::time_point> first_stop() const {
    std::lock_guard lock(mutex_);
    return first_stop_;
  }

 protected:
  void SendWheelSpeeds(const WheelSpeeds&) override {}
  void SendStop() override {
    std::lock_guard lock(mutex_);
    if (!first_stop_) first_stop_ = SteadyClock::now();
  }

 private:
  mutable std::mutex mutex_;
  std::optional<SteadyClock::time_point> first_stop_;
};

TEST(CameraStationDevices, FramesAreStampedWithTheStationsClock) {
  SimulatedClock clock(5.0);
  CameraStationDevices devices(std::make_unique<StallingCamera>(0, std::chrono::milliseconds(0)),
                               std::make_unique<StopRecordingRobot>(), clock, 0.5);
  EXPECT_DOUBLE_EQ(devices.NextFrame().stamp_s, 5.0);
  clock.SleepFor(0.25);
  EXPECT_DOUBLE_EQ(devices.NextFrame().stamp_s, 5.25);
  EXPECT_FALSE(devices.robot().stopped());
}

TEST(CameraStationDevices, AStalledCameraStopsTheWheelsWithinThePoseTimeout) {
  SystemClock clock;
  auto robot = std::make_unique<StopRecordingRobot>();
  const StopRecordingRobot* recorded = robot.get();
  CameraStationDevices devices(std::make_unique<StallingCamera>(2, std::chrono::milliseconds(900)), std::move(robot),
                               clock, 0.5);
  devices.NextFrame();
  const SteadyClock::time_point read_start = SteadyClock::now();
  try {
    devices.NextFrame();
    FAIL() << "a stalled read returned a frame";
  } catch (const CameraError& error) {
    EXPECT_NE(std::string(error.what()).find("stalled"), std::string::npos) << error.what();
  }
  ASSERT_TRUE(recorded->first_stop().has_value());
  const double stop_after_s = std::chrono::duration<double>(*recorded->first_stop() - read_start).count();
  EXPECT_GE(stop_after_s, 0.5);
  EXPECT_LT(stop_after_s, 0.7);  // the watchdog looks every 10 ms; a loaded machine may be late
  // The next read is on time again and the robot may drive once resumed.
  devices.robot().Resume();
  devices.NextFrame();
  EXPECT_FALSE(devices.robot().stopped());
}

}  // namespace
}  // namespace sam::bridge
