// A station as the bridge's host sees it: the Reset/Step logic that runs the station's hardware
// (camera, tag tracker, robot driver) against the instance's mirror simulation, and a stop for its
// robot. The stations part implements it (TrackedStation); the bridge's host (station pool,
// instance, safety stops) needs only this interface.
#pragma once

#include <memory>
#include <string>

#include "robot_bridge/bridge/stop_signal.h"
#include "server/sim/environment.h"

namespace sam::bridge {

class Station {
 public:
  virtual ~Station() = default;

  // Stops the robot's wheels now. Any thread, at any time (also while Reset or Step runs);
  // returns promptly. The caller logs `cause`; the driver may log it too.
  virtual void StopRobot(const std::string& cause) = 0;

  // One episode's calls, on the instance's worker, one at a time. `mirror` is the instance's
  // simulation in mirror mode (its room is the station's). Both return promptly once `stop`
  // is raised (a stopped Step throws sim::StepAbandonedError or returns the state reached).
  // Reset waits until the robot and the cubes are seen (a person sets the table), else throws
  // sim::EpisodeStateError naming what is missing.
  // Like sim::EnvironmentInterface, both return buffers of their own (the mirror's or the
  // station's), valid until the next Reset or Step.
  virtual const sim::Observation& Reset(sim::Environment& mirror, const StopSignal& stop) = 0;
  virtual const sim::StepResult& Step(sim::Environment& mirror, int action, const StopSignal& stop) = 0;
  // A PNG of the camera's debug view now (detections, room frame, mirrored state), for GetScene;
  // on the instance's worker.
  virtual std::string CameraViewPng() const = 0;
};

}  // namespace sam::bridge
