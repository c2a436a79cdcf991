// A real station's devices: a camera source (live, file or folder) and a robot driver. Every
// frame is stamped with the station's clock when it is read, so poses age on the same clock the
// wheels are stopped by, whatever the source.
#pragma once

#include <memory>

#include "robot_bridge/bridge/clock.h"
#include "robot_bridge/stations/station_devices.h"

namespace sam::bridge {

class CameraStationDevices final : public StationDevices {
 public:
  CameraStationDevices(std::unique_ptr<CameraSource> camera, std::unique_ptr<RobotDriver> robot, Clock& clock);

  // Throws CameraError when the source has no more frames (the end of a file or folder).
  CameraFrame NextFrame() override;
  RobotDriver& robot() override { return *robot_; }
  std::string Describe() const override;

 private:
  std::unique_ptr<CameraSource> camera_;
  std::unique_ptr<RobotDriver> robot_;
  Clock& clock_;
};

}  // namespace sam::bridge
