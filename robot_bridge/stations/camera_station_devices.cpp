#include "robot_bridge/stations/camera_station_devices.h"

#include "robot_bridge/vision/vision_errors.h"

namespace sam::bridge {

CameraStationDevices::CameraStationDevices(std::unique_ptr<CameraSource> camera, std::unique_ptr<RobotDriver> robot,
                                           Clock& clock)
    : camera_(std::move(camera)), robot_(std::move(robot)), clock_(clock) {}

CameraFrame CameraStationDevices::NextFrame() {
  std::optional<CameraFrame> frame = camera_->Read();
  if (!frame) throw CameraError("camera " + camera_->Describe() + " has no more frames");
  frame->stamp_s = clock_.now_s();
  return std::move(*frame);
}

std::string CameraStationDevices::Describe() const {
  return "camera " + camera_->Describe() + ", robot " + robot_->name();
}

}  // namespace sam::bridge
