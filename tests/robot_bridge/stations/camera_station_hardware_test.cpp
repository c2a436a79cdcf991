// A real station's hardware with a camera that stalls: the watchdog stops the wheels once a read
// has waited the pose timeout, and the read then fails; frames are stamped with the station's
// clock. On simulated time: a stalled read moves the clock past (or not past) the timeout, then
// waits for the watchdog, so nothing here depends on how fast the machine is.
#include "robot_bridge/stations/camera_station_hardware.h"

#include <gtest/gtest.h>

#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include "robot_bridge/vision/vision_errors.h"
#include "tests/server/test_time.h"

namespace sam::bridge {
namespace {

// Records the time of the first stop on the station's clock.
class StopRecordingRobot final : public RobotDriver {
 public:
  explicit StopRecordingRobot(const Clock& clock) : RobotDriver("recording robot", RobotLimits{}), clock_(clock) {}
  std::optional<double> first_stop_s() const {
    std::lock_guard lock(mutex_);
    return first_stop_s_;
  }

 protected:
  void SendWheelSpeeds(const WheelSpeeds&) override {}
  void SendStop() override {
    std::lock_guard lock(mutex_);
    if (!first_stop_s_) first_stop_s_ = clock_.now_s();
  }

 private:
  const Clock& clock_;
  mutable std::mutex mutex_;
  std::optional<double> first_stop_s_;
};

// Frames at once, except read number `stalled_read`, which takes `stall_s` of the clock's time
// and, when that passes the timeout, returns only once the watchdog has stopped the robot.
class StallingCamera final : public CameraSource {
 public:
  StallingCamera(Clock& clock, int stalled_read, double stall_s, std::function<bool()> stopped)
      : clock_(clock), stalled_read_(stalled_read), stall_s_(stall_s), stopped_(std::move(stopped)) {}
  std::optional<CameraFrame> Read() override {
    if (++reads_ == stalled_read_) {
      clock_.SleepFor(stall_s_);
      if (stall_s_ > kPoseTimeout_s) {
        EXPECT_TRUE(sam::testing::PollUntil(stopped_)) << "the watchdog never stopped";
      }
    }
    return CameraFrame{cv::Mat(4, 4, CV_8UC3, cv::Scalar(0, 0, 0)), 123.0};
  }
  std::string Describe() const override { return "stalling test camera"; }
  static constexpr double kPoseTimeout_s = 0.5;

 private:
  Clock& clock_;
  int reads_ = 0;
  const int stalled_read_;
  const double stall_s_;
  std::function<bool()> stopped_;
};

struct StallingStation {
  StallingStation(int stalled_read, double stall_s) {
    auto robot = std::make_unique<StopRecordingRobot>(clock);
    recorded = robot.get();
    hardware = std::make_unique<CameraStationHardware>(
        std::make_unique<StallingCamera>(clock, stalled_read, stall_s,
                                         [this] { return recorded->first_stop_s().has_value(); }),
        std::move(robot), clock, StallingCamera::kPoseTimeout_s);
  }
  SimulatedClock clock{5.0};
  const StopRecordingRobot* recorded = nullptr;
  std::unique_ptr<CameraStationHardware> hardware;
};

TEST(CameraStationHardware, FramesAreStampedWithTheStationsClock) {
  StallingStation station(0, 0.0);
  EXPECT_DOUBLE_EQ(station.hardware->NextFrame().stamp_s, 5.0);
  station.clock.SleepFor(0.25);
  EXPECT_DOUBLE_EQ(station.hardware->NextFrame().stamp_s, 5.25);
  EXPECT_FALSE(station.hardware->robot().stopped());
}

TEST(CameraStationHardware, AReadWithinThePoseTimeoutKeepsTheWheels) {
  StallingStation station(2, 0.4);
  station.hardware->NextFrame();
  EXPECT_DOUBLE_EQ(station.hardware->NextFrame().stamp_s, 5.4);
  EXPECT_FALSE(station.hardware->robot().stopped());
  EXPECT_FALSE(station.recorded->first_stop_s().has_value());
}

TEST(CameraStationHardware, AStalledCameraStopsTheWheelsOnceThePoseTimeoutHasPassed) {
  StallingStation station(2, 0.6);
  station.hardware->NextFrame();
  const double read_start_s = station.clock.now_s();
  try {
    station.hardware->NextFrame();
    FAIL() << "a stalled read returned a frame";
  } catch (const CameraError& error) {
    EXPECT_NE(std::string(error.what()).find("stalled"), std::string::npos) << error.what();
  }
  ASSERT_TRUE(station.recorded->first_stop_s().has_value());
  EXPECT_GT(*station.recorded->first_stop_s() - read_start_s, StallingCamera::kPoseTimeout_s);
  // The next read is on time again and the robot may drive once resumed.
  station.hardware->robot().Resume();
  station.hardware->NextFrame();
  EXPECT_FALSE(station.hardware->robot().stopped());
}

}  // namespace
}  // namespace sam::bridge
