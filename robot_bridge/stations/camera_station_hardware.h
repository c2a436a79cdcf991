// A real station's hardware: a camera source (live, file or folder) and a robot driver. Every
// frame is stamped with the station's clock when it is read, so poses age on the same clock the
// wheels are stopped by, whatever the source. A watchdog stops the wheels when a read waits longer
// than the pose timeout (a stalled camera gives the control loop no frame to stop them on).
#pragma once

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "robot_bridge/bridge/clock.h"
#include "robot_bridge/stations/station_hardware.h"

namespace sam::bridge {

class CameraStationHardware final : public StationHardware {
 public:
  // `pose_timeout_s` is the longest a read may wait, on `clock`, before the watchdog stops the
  // robot.
  CameraStationHardware(std::unique_ptr<CameraSource> camera, std::unique_ptr<RobotDriver> robot, Clock& clock,
                        double pose_timeout_s);
  ~CameraStationHardware() override;

  // Throws CameraError when the source has no more frames (the end of a file or folder) and when
  // the read waited so long that the watchdog stopped the robot.
  CameraFrame NextFrame() override;
  RobotDriver& robot() override { return *robot_; }
  std::string Describe() const override;

 private:
  void Watch();

  std::unique_ptr<CameraSource> camera_;
  std::unique_ptr<RobotDriver> robot_;
  Clock& clock_;
  const double pose_timeout_s_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<double> reading_since_s_;  // on clock_; guarded by mutex_
  bool stalled_ = false;                   // guarded by mutex_
  bool closing_ = false;                   // guarded by mutex_
  std::thread watchdog_;
};

}  // namespace sam::bridge
