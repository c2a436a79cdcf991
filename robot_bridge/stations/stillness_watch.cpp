#include "robot_bridge/stations/stillness_watch.h"

#include <cmath>

namespace sam::bridge {

bool StillnessWatch::Same(const sim::Pose2& a, const sim::Pose2& b) const {
  return sim::Distance(a.position(), b.position()) <= tolerance_m_ &&
         std::abs(sim::HeadingDifference(a.heading_rad, b.heading_rad)) <= tolerance_rad_;
}

bool StillnessWatch::Same(const TrackedPoses& a, const TrackedPoses& b) const {
  if (a.robot.has_value() != b.robot.has_value()) return false;
  if (a.robot && !Same(*a.robot, *b.robot)) return false;
  if (a.cubes.size() != b.cubes.size()) return false;
  for (const auto& [id, pose] : a.cubes) {
    const auto other = b.cubes.find(id);
    if (other == b.cubes.end() || !Same(pose, other->second)) return false;
  }
  return true;
}

bool StillnessWatch::Update(const TrackedPoses& poses, double stamp_s) {
  if (!reference_ || !Same(*reference_, poses)) {
    reference_ = poses;
    still_since_s_ = stamp_s;
  }
  return stamp_s - still_since_s_ >= still_time_s_;
}

}  // namespace sam::bridge
