#include "robot_bridge/fake_world/physics_plant.h"

#include <algorithm>
#include <cmath>

#include "server/sim/constants.h"

namespace sam::bridge {

sim::Pose2 PhysicsPlant::pose() const { return world_.Scene()->robot; }

double PhysicsPlant::step_s() const { return sim::kPhysicsTimeStep_s; }

void PhysicsPlant::Drive(double forward_m_per_s, double turn_rad_per_s, double duration_s) {
  pending_s_ += duration_s;
  // A hair of slack, so that steps' worth of time summed in floating point counts whole.
  const double steps = std::floor(pending_s_ / sim::kPhysicsTimeStep_s + 1e-6);
  if (steps < 1) return;
  pending_s_ = std::max(0.0, pending_s_ - steps * sim::kPhysicsTimeStep_s);
  world_.DriveRobotWithVelocity(forward_m_per_s, turn_rad_per_s, steps * sim::kPhysicsTimeStep_s);
}

}  // namespace sam::bridge
