// One tracked object's pose over time: a small-motion deadband and exponential smoothing against
// jitter, and rejection of jumps impossible for the time elapsed (until the same jump has been seen
// a few frames in a row: then the object really was moved, e.g. by a person, and the filter follows).
#pragma once

#include <optional>

#include "server/sim/geometry.h"

namespace sam::bridge {

struct PoseFilterOptions {
  double deadband_m = 0.0015;   // smaller moves (and turns below deadband_rad) keep the held pose
  double deadband_rad = 0.013;  // about 0.75 degrees
  double smoothing = 0.6;       // weight of a new measurement outside the deadband, (0, 1]; 1 = none
  double max_speed_m_per_s = 0.5;
  double max_turn_rate_rad_per_s = 6.0;
  double jump_slack_m = 0.01;  // allowed beyond max speed x time (noise, frame timing)
  double jump_slack_rad = 0.15;
  int confirm_jump_frames = 3;  // a jump seen this many frames in a row is taken
};

// Throws ConfigError naming the option and what is allowed.
void CheckPoseFilterOptions(const PoseFilterOptions& options, const char* which);

class PoseFilter {
 public:
  explicit PoseFilter(const PoseFilterOptions& options) : options_(options) {}

  // Returns false when the measurement is rejected as an outlier (the held pose stays).
  bool Update(const sim::Pose2& measured, double stamp_s);

  bool has_pose() const { return pose_.has_value(); }
  const sim::Pose2& pose() const { return *pose_; }  // asserts has_pose()
  double stamp_s() const { return stamp_s_; }        // of the last accepted measurement

 private:
  bool IsJump(const sim::Pose2& from, const sim::Pose2& to, double elapsed_s) const;

  PoseFilterOptions options_;
  std::optional<sim::Pose2> pose_;
  double stamp_s_ = 0.0;
  std::optional<sim::Pose2> pending_jump_;
  double pending_stamp_s_ = 0.0;
  int pending_count_ = 0;
};

}  // namespace sam::bridge
