#include "robot_bridge/fake_world/kinematic_plant.h"

#include <algorithm>
#include <cmath>

namespace sam::bridge {

namespace {

// The pose after driving on an arc (or a line) from `pose`.
sim::Pose2 Integrate(const sim::Pose2& pose, double forward_m_per_s, double turn_rad_per_s, double duration_s) {
  const double turn_rad = turn_rad_per_s * duration_s;
  const double distance_m = forward_m_per_s * duration_s;
  sim::Pose2 next = pose;
  if (std::abs(turn_rad) < 1e-9) {
    next.x_m += distance_m * std::cos(pose.heading_rad);
    next.y_m += distance_m * std::sin(pose.heading_rad);
  } else {
    const double radius_m = distance_m / turn_rad;
    next.x_m += radius_m * (std::sin(pose.heading_rad + turn_rad) - std::sin(pose.heading_rad));
    next.y_m -= radius_m * (std::cos(pose.heading_rad + turn_rad) - std::cos(pose.heading_rad));
  }
  next.heading_rad = sim::WrapHeading(pose.heading_rad + turn_rad);
  return next;
}

// Steps short enough that a blocked pose is found within a millimetre or half a degree.
constexpr double kCheckDistance_m = 0.001;
constexpr double kCheckTurn_rad = 0.01;

}  // namespace

KinematicPlant::KinematicPlant(const sim::Pose2& start, BlockedPredicate blocked)
    : pose_(start), is_blocked_(std::move(blocked)) {}

void KinematicPlant::Drive(double forward_m_per_s, double turn_rad_per_s, double duration_s) {
  blocked_ = false;
  if (duration_s <= 0) return;
  if (!is_blocked_) {
    pose_ = Integrate(pose_, forward_m_per_s, turn_rad_per_s, duration_s);
    return;
  }
  const double steps = std::max({1.0, std::ceil(std::abs(forward_m_per_s) * duration_s / kCheckDistance_m),
                                 std::ceil(std::abs(turn_rad_per_s) * duration_s / kCheckTurn_rad)});
  const double step_s = duration_s / steps;
  for (int i = 0; i < static_cast<int>(steps); ++i) {
    const sim::Pose2 next = Integrate(pose_, forward_m_per_s, turn_rad_per_s, step_s);
    if (is_blocked_(next)) {
      blocked_ = true;
      return;
    }
    pose_ = next;
  }
}

}  // namespace sam::bridge
