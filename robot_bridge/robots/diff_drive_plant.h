// What moves a simulated differential-drive robot: a kinematic model here, a physics world in
// the fake world (sim::Environment::DriveRobotWithVelocity behind this same interface).
#pragma once

#include "server/sim/geometry.h"

namespace sam::bridge {

class DiffDrivePlant {
 public:
  virtual ~DiffDrivePlant() = default;
  virtual sim::Pose2 pose() const = 0;
  // Moves the robot at these body velocities (counter-clockwise turn positive) for `duration_s`.
  virtual void Drive(double forward_m_per_s, double turn_rad_per_s, double duration_s) = 0;
};

}  // namespace sam::bridge
