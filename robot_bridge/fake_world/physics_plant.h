// The fake world's robot body: a DiffDrivePlant over a simulation's robot
// (sim::Environment::DriveRobotWithVelocity), so walls stop it and cubes are pushed. Drives come
// in whole physics steps; time asked for in between is kept until a step's worth has gathered.
#pragma once

#include "robot_bridge/fake_world/diff_drive_plant.h"
#include "server/sim/environment.h"

namespace sam::bridge {

class PhysicsPlant final : public DiffDrivePlant {
 public:
  explicit PhysicsPlant(sim::Environment& world) : world_(world) {}  // `world` must outlive the plant

  sim::Pose2 pose() const override;
  void Drive(double forward_m_per_s, double turn_rad_per_s, double duration_s) override;
  double step_s() const override;
  // Forgets time gathered for a step not yet driven (a new episode).
  void Restart() { pending_s_ = 0.0; }

 private:
  sim::Environment& world_;
  double pending_s_ = 0.0;
};

}  // namespace sam::bridge
