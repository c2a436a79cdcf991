#include "robot_bridge/stations/camera_station_hardware.h"

#include "robot_bridge/vision/vision_errors.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

namespace {
constexpr std::chrono::milliseconds kWatchInterval{10};
}  // namespace

CameraStationHardware::CameraStationHardware(std::unique_ptr<CameraSource> camera, std::unique_ptr<RobotDriver> robot,
                                             Clock& clock, double pose_timeout_s)
    : camera_(std::move(camera)),
      robot_(std::move(robot)),
      clock_(clock),
      pose_timeout_s_(pose_timeout_s),
      watchdog_([this] { Watch(); }) {}

CameraStationHardware::~CameraStationHardware() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  watchdog_.join();
}

void CameraStationHardware::Watch() {
  std::unique_lock lock(mutex_);
  while (!closing_) {
    changed_.wait_for(lock, kWatchInterval);
    if (!reading_since_s_ || stalled_) continue;
    const double waited_s = clock_.now_s() - *reading_since_s_;
    if (waited_s > pose_timeout_s_) {
      stalled_ = true;
      lock.unlock();
      robot_->Stop("camera " + camera_->Describe() + " gave no frame for " + sim::FormatDoubleText(waited_s) +
                   " s (timing.pose_timeout_s)");
      lock.lock();
    }
  }
}

CameraFrame CameraStationHardware::NextFrame() {
  {
    std::lock_guard lock(mutex_);
    reading_since_s_ = clock_.now_s();
    stalled_ = false;
  }
  std::optional<CameraFrame> frame;
  try {
    frame = camera_->Read();
  } catch (...) {
    std::lock_guard lock(mutex_);
    reading_since_s_.reset();
    throw;
  }
  bool stalled = false;
  {
    std::lock_guard lock(mutex_);
    reading_since_s_.reset();
    stalled = stalled_;
  }
  if (stalled) throw CameraError("camera " + camera_->Describe() + " stalled: the robot was stopped");
  if (!frame) throw CameraError("camera " + camera_->Describe() + " has no more frames");
  frame->stamp_s = clock_.now_s();
  return std::move(*frame);
}

std::string CameraStationHardware::Describe() const {
  return "camera " + camera_->Describe() + ", robot " + robot_->name();
}

}  // namespace sam::bridge
