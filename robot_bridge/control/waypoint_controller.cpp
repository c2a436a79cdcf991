#include "robot_bridge/control/waypoint_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <spdlog/spdlog.h>

namespace sam::bridge {

namespace {

double Dot(sim::Vec2 a, sim::Vec2 b) { return a.x_m * b.x_m + a.y_m * b.y_m; }
sim::Vec2 Minus(sim::Vec2 a, sim::Vec2 b) { return {a.x_m - b.x_m, a.y_m - b.y_m}; }
double Bearing(sim::Vec2 from, sim::Vec2 to) { return std::atan2(to.y_m - from.y_m, to.x_m - from.x_m); }

constexpr double kOdometryStep_m = 0.005;

}  // namespace

std::string_view ControlOutcomeName(ControlOutcome outcome) {
  switch (outcome) {
    case ControlOutcome::kActive: return "active";
    case ControlOutcome::kReached: return "reached";
    case ControlOutcome::kBlocked: return "blocked";
    case ControlOutcome::kTimedOut: return "timed out";
    case ControlOutcome::kStopped: return "stopped";
  }
  return "?";
}

WaypointController::WaypointController(const RobotLimits& limits, const WaypointControllerOptions& options)
    : limits_(limits), options_(options) {}

void WaypointController::Start(const std::vector<sim::Vec2>& waypoints_m, bool backs_up_to_last_waypoint,
                               double now_s) {
  if (waypoints_m.empty())
    throw std::invalid_argument("WaypointController::Start: no waypoints (the first is the start)");
  waypoints_m_ = waypoints_m;
  backs_up_ = backs_up_to_last_waypoint;
  start_s_ = now_s;
  target_ = std::min<std::size_t>(1, waypoints_m_.size() - 1);
  phase_ = ControlPhase::kTurning;
  outcome_ = ControlOutcome::kActive;
  stop_requested_ = false;
  odometry_anchor_.reset();
  distance_driven_m_ = 0.0;
  commanded_history_.clear();
  waiting_for_pose_ = false;
}

ControlCommand WaypointController::Finish(ControlOutcome outcome) {
  outcome_ = outcome;
  return {WheelSpeeds{}, outcome_, false};
}

ControlCommand WaypointController::Update(const sim::Pose2& robot, double pose_stamp_s, double now_s) {
  if (outcome_ != ControlOutcome::kActive) return {WheelSpeeds{}, outcome_, false};
  if (stop_requested_) return Finish(ControlOutcome::kStopped);
  if (now_s - start_s_ > options_.timeout_s) return Finish(ControlOutcome::kTimedOut);
  if (now_s - pose_stamp_s > options_.pose_timeout_s) {
    if (!waiting_for_pose_) {
      spdlog::warn("waypoint controller: stopping the wheels: the robot's pose is {:.2f} s old (more than {} s)",
                   now_s - pose_stamp_s, options_.pose_timeout_s);
    }
    waiting_for_pose_ = true;
    // Not commanded while waiting: the wait is no lack of progress.
    commanded_history_.clear();
    return {WheelSpeeds{}, ControlOutcome::kActive, true};
  }
  if (waiting_for_pose_) spdlog::info("waypoint controller: fresh robot poses again, driving on");
  waiting_for_pose_ = false;
  // Counted in steps of a few millimetres, so that tracking jitter does not add up to distance.
  if (!odometry_anchor_) odometry_anchor_ = robot.position();
  if (sim::Distance(*odometry_anchor_, robot.position()) >= kOdometryStep_m) {
    distance_driven_m_ += sim::Distance(*odometry_anchor_, robot.position());
    odometry_anchor_ = robot.position();
  }

  const std::size_t last = waypoints_m_.size() - 1;
  while (true) {
    const double distance_m = sim::Distance(robot.position(), waypoints_m_[target_]);
    if (target_ == last) {
      if (distance_m <= options_.goal_tolerance_m) return Finish(ControlOutcome::kReached);
      break;
    }
    const sim::Vec2 segment = Minus(waypoints_m_[target_], waypoints_m_[target_ - 1]);
    const bool past = Dot(Minus(robot.position(), waypoints_m_[target_]), segment) > 0;
    if (distance_m > options_.waypoint_tolerance_m && !past) break;
    ++target_;
    phase_ = ControlPhase::kTurning;
  }

  const sim::Vec2 target = waypoints_m_[target_];
  const double distance_m = sim::Distance(robot.position(), target);
  double direction = target_ == last && backs_up_ ? -1.0 : 1.0;
  double error_rad = sim::HeadingDifference(robot.heading_rad, Bearing(robot.position(), target) +
                                                                   (direction < 0 ? std::numbers::pi : 0.0));
  if (target_ == last && distance_m < options_.reverse_near_goal_m && std::abs(error_rad) > std::numbers::pi / 2) {
    direction = -direction;
    error_rad = sim::WrapHeading(error_rad + std::numbers::pi);
  }

  if (phase_ == ControlPhase::kTurning && std::abs(error_rad) <= options_.aligned_heading_rad)
    phase_ = ControlPhase::kDriving;
  if (phase_ == ControlPhase::kDriving && std::abs(error_rad) > options_.return_heading_rad)
    phase_ = ControlPhase::kTurning;

  const double turn_rad_per_s = std::clamp(options_.heading_gain_per_s * error_rad, -limits_.max_turn_rate_rad_per_s,
                                           limits_.max_turn_rate_rad_per_s);
  WheelSpeeds wheels;
  if (phase_ == ControlPhase::kTurning) {
    const double min_rate = std::min(options_.min_turn_rate_rad_per_s, limits_.max_turn_rate_rad_per_s);
    wheels = Wheels(0.0, std::abs(turn_rad_per_s) < min_rate ? std::copysign(min_rate, error_rad) : turn_rad_per_s);
  } else {
    const double fraction = std::clamp(DistanceToNextStop_m(robot.position()) / options_.slow_down_distance_m,
                                       options_.min_speed_fraction, 1.0);
    wheels = Wheels(direction * fraction * limits_.max_wheel_speed_m_per_s, turn_rad_per_s);
  }
  if (Blocked(robot, now_s)) return Finish(ControlOutcome::kBlocked);
  return {wheels, ControlOutcome::kActive, false};
}

// Along the path to the last waypoint or, before it, to the first waypoint where the path turns
// so sharply that the robot will stop there and turn in place.
double WaypointController::DistanceToNextStop_m(sim::Vec2 robot) const {
  double distance_m = sim::Distance(robot, waypoints_m_[target_]);
  for (std::size_t k = target_; k + 1 < waypoints_m_.size(); ++k) {
    const double turn_rad = std::abs(sim::HeadingDifference(Bearing(waypoints_m_[k - 1], waypoints_m_[k]),
                                                            Bearing(waypoints_m_[k], waypoints_m_[k + 1])));
    if (turn_rad > options_.return_heading_rad) break;
    distance_m += sim::Distance(waypoints_m_[k], waypoints_m_[k + 1]);
  }
  return distance_m;
}

// Wheel speeds for a body velocity; the turn keeps its rate and the forward speed gives way when a
// wheel would pass its limit.
WheelSpeeds WaypointController::Wheels(double forward_m_per_s, double turn_rad_per_s) const {
  const double max_wheel = limits_.max_wheel_speed_m_per_s;
  double turn_part = turn_rad_per_s * limits_.track_width_m / 2;
  turn_part = std::clamp(turn_part, -max_wheel, max_wheel);
  const double forward_room = max_wheel - std::abs(turn_part);
  const double forward = std::clamp(forward_m_per_s, -forward_room, forward_room);
  return {forward - turn_part, forward + turn_part};
}

bool WaypointController::Blocked(const sim::Pose2& robot, double now_s) {
  commanded_history_.push_back({now_s, robot});
  while (commanded_history_.size() > 1 && now_s - commanded_history_[1].time_s >= options_.blocked_after_s) {
    commanded_history_.pop_front();
  }
  const Sample& oldest = commanded_history_.front();
  if (now_s - oldest.time_s < options_.blocked_after_s) return false;
  // Progress is leaving the neighbourhood of where the window began at any time in it: a robot
  // that turned one way and then back has made progress although it ends where it began.
  for (const Sample& sample : commanded_history_) {
    if (sim::Distance(oldest.pose.position(), sample.pose.position()) > options_.progress_distance_m ||
        std::abs(sim::HeadingDifference(oldest.pose.heading_rad, sample.pose.heading_rad)) >
            options_.progress_turn_rad) {
      return false;
    }
  }
  return true;
}

}  // namespace sam::bridge
