// What moves a simulated differential-drive robot: a kinematic model (KinematicPlant) or the fake
// world's physics (PhysicsPlant: sim::Environment::DriveRobotWithVelocity behind this same interface).
#pragma once

#include "server/sim/geometry.h"

namespace sam::bridge {

class DiffDrivePlant {
 public:
  virtual ~DiffDrivePlant() = default;
  virtual sim::Pose2 pose() const = 0;
  // Moves the robot at these body velocities (counter-clockwise turn positive) for `duration_s`.
  virtual void Drive(double forward_m_per_s, double turn_rad_per_s, double duration_s) = 0;
  // The longest Drive the robot should ask for at once: its wheel speeds change between two
  // (a physics plant would say a whole number of physics steps).
  virtual double step_s() const { return 0.005; }
};

}  // namespace sam::bridge
