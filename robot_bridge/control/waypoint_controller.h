// Drives a robot along the waypoints the simulation planned, from tracked poses, the way the
// simulation drives its robot (docs/ROBOT.md): turn in place towards the next waypoint, then drive
// to it correcting the heading, slowing near the last one; past a heading error of about 30° stop
// and turn in place again. Done within 1 cm of the last waypoint; blocked (a collision) when the
// robot makes no progress for a while although commanded; timed out after a limit; stopped on
// request. Every time is explicit (now_s), so it runs on any clock.
#pragma once

#include <atomic>
#include <cstddef>
#include <deque>
#include <optional>
#include <string_view>
#include <vector>

#include "robot_bridge/robots/robot_driver.h"
#include "robot_bridge/robots/robot_limits.h"
#include "server/sim/environment.h"
#include "server/sim/geometry.h"

namespace sam::bridge {

struct WaypointControllerOptions {
  double goal_tolerance_m = 0.01;        // done this close to the last waypoint
  double waypoint_tolerance_m = 0.02;    // an intermediate waypoint is passed this close (or once past it)
  double aligned_heading_rad = 0.087;    // turning in place ends within 5° of the waypoint's bearing
  double return_heading_rad = 0.524;     // driving stops and turns in place again past 30°
  double heading_gain_per_s = 3.0;       // turn rate per radian of heading error
  double min_turn_rate_rad_per_s = 0.3;  // turning in place no slower than this
  // Within this of a stop (the last waypoint or a sharp turn) the speed falls linearly ...
  double slow_down_distance_m = 0.08;
  double min_speed_fraction = 0.1;    // ... down to this fraction of the top speed
  double reverse_near_goal_m = 0.03;  // this close to the goal, back up to it rather than turn round
  double blocked_after_s = 1.5;       // commanded for this long with no progress: blocked
  double progress_distance_m = 0.01;  // progress is getting this far from where the window began ...
  double progress_turn_rad = 0.1;     // ... or turning this far from it, within blocked_after_s
  double timeout_s = 30.0;            // the whole action
  double pose_timeout_s = 0.5;        // an older pose stops the wheels until a fresh one comes
};

enum class ControlOutcome { kActive, kReached, kBlocked, kTimedOut, kStopped };
std::string_view ControlOutcomeName(ControlOutcome outcome);  // "active", "reached", "blocked", ...

enum class ControlPhase { kTurning, kDriving };

struct ControlCommand {
  WheelSpeeds wheels;  // within the robot's limits; zero unless kActive
  ControlOutcome outcome = ControlOutcome::kActive;
  bool pose_stale = false;  // the pose was older than pose_timeout_s: wheels zero
};

class WaypointController {
 public:
  explicit WaypointController(const RobotLimits& limits, const WaypointControllerOptions& options = {});

  // A new action: `waypoints_m` as sim::ActionPlan::waypoints_m (the first is where the robot
  // was when planned), `backs_up_to_last_waypoint` as its flag (the last segment is driven
  // backwards). Throws std::invalid_argument for an empty list.
  void Start(const std::vector<sim::Vec2>& waypoints_m, bool backs_up_to_last_waypoint, double now_s);
  // The same for what the mirror planned (sim::Environment's ActionPlan).
  void Start(const sim::ActionPlan& plan, double now_s) {
    Start(plan.waypoints_m, plan.backs_up_to_last_waypoint, now_s);
  }

  // One control step from the robot's tracked pose, seen at `pose_stamp_s`. A pose older than
  // pose_timeout_s gives zero speeds (logged once, with the ages, when the wait begins); the
  // action goes on when fresh poses come back, within its timeout.
  ControlCommand Update(const sim::Pose2& robot, double pose_stamp_s, double now_s);

  // Ends the action at the next Update with kStopped. Safe from any thread.
  void RequestStop() { stop_requested_ = true; }

  ControlOutcome outcome() const { return outcome_; }
  ControlPhase phase() const { return phase_; }
  std::size_t target_index() const { return target_; }             // the waypoint driven to now
  double distance_driven_m() const { return distance_driven_m_; }  // from tracked poses, to 5 mm
  double elapsed_s(double now_s) const { return now_s - start_s_; }

 private:
  ControlCommand Finish(ControlOutcome outcome);
  WheelSpeeds Wheels(double forward_m_per_s, double turn_rad_per_s) const;
  double DistanceToNextStop_m(sim::Vec2 robot) const;
  bool Blocked(const sim::Pose2& robot, double now_s);

  const RobotLimits limits_;
  const WaypointControllerOptions options_;
  std::vector<sim::Vec2> waypoints_m_;
  bool backs_up_ = false;
  double start_s_ = 0.0;
  std::size_t target_ = 0;
  ControlPhase phase_ = ControlPhase::kTurning;
  ControlOutcome outcome_ = ControlOutcome::kStopped;
  std::atomic<bool> stop_requested_ = false;
  std::optional<sim::Vec2> odometry_anchor_;
  double distance_driven_m_ = 0.0;
  struct Sample {
    double time_s;
    sim::Pose2 pose;
  };
  std::deque<Sample> commanded_history_;
  bool waiting_for_pose_ = false;  // poses while commanded, over the last blocked_after_s
};

}  // namespace sam::bridge
