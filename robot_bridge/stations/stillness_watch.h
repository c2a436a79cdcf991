// Whether the tracked scene has stopped moving: the robot's and every cube's pose unchanged
// (within a tolerance well above the tracker's deadband) and no cube come or gone, for a while.
// A step returns only once the table is still, so the mirror gets poses that stay true.
#pragma once

#include <map>
#include <optional>

#include "server/sim/geometry.h"

namespace sam::bridge {

struct TrackedPoses {
  std::optional<sim::Pose2> robot;
  std::map<int, sim::Pose2> cubes;  // by tag id
};

class StillnessWatch {
 public:
  StillnessWatch(double still_time_s, double tolerance_m = 0.002, double tolerance_rad = 0.02)
      : still_time_s_(still_time_s), tolerance_m_(tolerance_m), tolerance_rad_(tolerance_rad) {}

  // Feeds the poses seen at `stamp_s`; returns whether they have been unchanged for still_time_s.
  bool Update(const TrackedPoses& poses, double stamp_s);

 private:
  bool Same(const TrackedPoses& a, const TrackedPoses& b) const;
  bool Same(const sim::Pose2& a, const sim::Pose2& b) const;

  double still_time_s_;
  double tolerance_m_;
  double tolerance_rad_;
  std::optional<TrackedPoses> reference_;
  double still_since_s_ = 0.0;
};

}  // namespace sam::bridge
