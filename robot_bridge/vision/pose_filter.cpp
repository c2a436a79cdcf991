#include "robot_bridge/vision/pose_filter.h"

#include <cassert>
#include <cmath>
#include <string>

#include "robot_bridge/config/config_error.h"
#include "server/sim/text_values.h"

namespace sam::bridge {
namespace {

constexpr double kMinElapsed_s = 1e-3;

}  // namespace

void CheckPoseFilterOptions(const PoseFilterOptions& options, const char* which) {
  auto require = [&](bool ok, const char* name, double value, const char* allowed) {
    if (!ok) {
      throw ConfigError(std::string(which) + "." + name + " must be " + allowed + ", got " +
                        sim::FormatDoubleText(value));
    }
  };
  require(options.deadband_m >= 0, "deadband_m", options.deadband_m, ">= 0");
  require(options.deadband_rad >= 0, "deadband_rad", options.deadband_rad, ">= 0");
  require(options.smoothing > 0 && options.smoothing <= 1, "smoothing", options.smoothing, "in (0, 1]");
  require(options.max_speed_m_per_s > 0, "max_speed_m_per_s", options.max_speed_m_per_s, "> 0");
  require(options.max_turn_rate_rad_per_s > 0, "max_turn_rate_rad_per_s", options.max_turn_rate_rad_per_s, "> 0");
  require(options.jump_slack_m >= 0, "jump_slack_m", options.jump_slack_m, ">= 0");
  require(options.jump_slack_rad >= 0, "jump_slack_rad", options.jump_slack_rad, ">= 0");
  require(options.confirm_jump_frames >= 1, "confirm_jump_frames", options.confirm_jump_frames, ">= 1");
}

bool PoseFilter::IsJump(const sim::Pose2& from, const sim::Pose2& to, double elapsed_s) const {
  const double elapsed = std::max(elapsed_s, kMinElapsed_s);
  const double moved_m = sim::Distance(from.position(), to.position());
  const double turned_rad = std::abs(sim::HeadingDifference(from.heading_rad, to.heading_rad));
  return moved_m > options_.max_speed_m_per_s * elapsed + options_.jump_slack_m ||
         turned_rad > options_.max_turn_rate_rad_per_s * elapsed + options_.jump_slack_rad;
}

bool PoseFilter::Update(const sim::Pose2& measured, double stamp_s) {
  if (!pose_) {
    pose_ = measured;
    stamp_s_ = stamp_s;
    return true;
  }
  if (IsJump(*pose_, measured, stamp_s - stamp_s_)) {
    // Consecutive jumps that agree with each other are one real move.
    const bool agrees = pending_jump_ && !IsJump(*pending_jump_, measured, stamp_s - pending_stamp_s_);
    pending_count_ = agrees ? pending_count_ + 1 : 1;
    pending_jump_ = measured;
    pending_stamp_s_ = stamp_s;
    if (pending_count_ < options_.confirm_jump_frames) return false;
    pose_ = measured;
    stamp_s_ = stamp_s;
    pending_jump_.reset();
    pending_count_ = 0;
    return true;
  }
  pending_jump_.reset();
  pending_count_ = 0;
  stamp_s_ = stamp_s;
  const double moved_m = sim::Distance(pose_->position(), measured.position());
  const double turned_rad = sim::HeadingDifference(pose_->heading_rad, measured.heading_rad);
  if (moved_m < options_.deadband_m && std::abs(turned_rad) < options_.deadband_rad) return true;
  const double a = options_.smoothing;
  pose_ = sim::Pose2{pose_->x_m + a * (measured.x_m - pose_->x_m), pose_->y_m + a * (measured.y_m - pose_->y_m),
                     sim::WrapHeading(pose_->heading_rad + a * turned_rad)};
  return true;
}

}  // namespace sam::bridge
