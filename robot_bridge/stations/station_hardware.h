// A station's hardware, what a tracked station runs on: frames of its table and its robot. A real station reads a
// camera and drives a Vector; the fake world renders a second simulation and drives a simulated
// robot in it, advancing that world to each frame it hands out.
#pragma once

#include <string>

#include "robot_bridge/robots/robot_driver.h"
#include "robot_bridge/vision/camera_source.h"

namespace sam::bridge {

class StationHardware {
 public:
  virtual ~StationHardware() = default;

  // The next frame of the table, stamped on the station's clock; waits until it comes. Throws
  // CameraError when the camera stops delivering.
  virtual CameraFrame NextFrame() = 0;
  // The robot; thread-safe (a safety stop comes from any thread).
  virtual RobotDriver& robot() = 0;
  // A new episode is about to wait for the table (the fake world lays a new one).
  virtual void BeginEpisode() {}
  // An action has ended and the scene is still (the fake world takes delivered cubes away).
  virtual void EndAction() {}
  virtual std::string Describe() const = 0;
};

}  // namespace sam::bridge
