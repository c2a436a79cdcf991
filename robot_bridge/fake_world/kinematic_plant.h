// A differential-drive robot moving exactly as its velocities say, unless a pose is blocked:
// then it stays at the last free pose along the way (a wall, for tests of a blocked robot).
#pragma once

#include <functional>

#include "robot_bridge/fake_world/diff_drive_plant.h"

namespace sam::bridge {

class KinematicPlant : public DiffDrivePlant {
 public:
  using BlockedPredicate = std::function<bool(const sim::Pose2&)>;
  explicit KinematicPlant(const sim::Pose2& start, BlockedPredicate blocked = {});

  sim::Pose2 pose() const override { return pose_; }
  void Drive(double forward_m_per_s, double turn_rad_per_s, double duration_s) override;
  void set_pose(const sim::Pose2& pose) { pose_ = pose; }
  // Whether the last Drive was cut short by a blocked pose.
  bool blocked() const { return blocked_; }

 private:
  sim::Pose2 pose_;
  BlockedPredicate is_blocked_;
  bool blocked_ = false;
};

}  // namespace sam::bridge
