#include "robot_bridge/control/waypoint_controller.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "robot_bridge/fake_world/kinematic_plant.h"
#include "robot_bridge/fake_world/simulated_diff_drive_robot.h"
#include "server/sim/random.h"

namespace sam::bridge {
namespace {

const RobotLimits kLimits{.max_wheel_speed_m_per_s = 0.15,
                          .max_turn_rate_rad_per_s = 2.0,
                          .max_wheel_acceleration_m_per_s2 = 1.0,
                          .track_width_m = 0.06};
constexpr double kCameraPeriod_s = 1.0 / 30;

// The closed loop of a station on a simulated robot: a tracked pose every camera frame (with
// tracking jitter), a control step, the robot's latency and wheel noise.
class Loop {
 public:
  Loop(const sim::Pose2& start, std::uint64_t seed, KinematicPlant::BlockedPredicate blocked = {},
       const WaypointControllerOptions& options = {})
      : plant_(start, std::move(blocked)),
        robot_("sim", kLimits, {.command_latency_s = 0.1, .wheel_speed_noise_m_per_s = 0.005, .seed = seed}, plant_),
        controller_(kLimits, options),
        jitter_(seed + 1000) {}

  // Runs the action to its end (or `max_s`); returns the outcome.
  ControlOutcome Run(const std::vector<sim::Vec2>& waypoints, bool backs_up, double max_s = 60.0) {
    controller_.Start(waypoints, backs_up, now_s_);
    while (now_s_ < max_s + start_s_) {
      const ControlCommand command = Step();
      if (command.outcome != ControlOutcome::kActive) break;
    }
    return controller_.outcome();
  }

  ControlCommand Step(double pose_age_s = 0.0) {
    const sim::Pose2 truth = plant_.pose();
    const sim::Pose2 tracked{truth.x_m + jitter_.Uniform(-0.001, 0.001), truth.y_m + jitter_.Uniform(-0.001, 0.001),
                             sim::WrapHeading(truth.heading_rad + jitter_.Uniform(-0.005, 0.005))};
    const ControlCommand command = controller_.Update(tracked, now_s_ - pose_age_s, now_s_);
    EXPECT_LE(std::abs(command.wheels.left_m_per_s), kLimits.max_wheel_speed_m_per_s + 1e-12);
    EXPECT_LE(std::abs(command.wheels.right_m_per_s), kLimits.max_wheel_speed_m_per_s + 1e-12);
    const double turn_rad_per_s = (command.wheels.right_m_per_s - command.wheels.left_m_per_s) / kLimits.track_width_m;
    EXPECT_LE(std::abs(turn_rad_per_s), kLimits.max_turn_rate_rad_per_s + 1e-9);
    robot_.SetWheelSpeeds(command.wheels.left_m_per_s, command.wheels.right_m_per_s);
    robot_.Advance(kCameraPeriod_s);
    now_s_ += kCameraPeriod_s;
    return command;
  }

  // Lets the robot come to rest with the wheels stopped.
  void Settle() {
    robot_.SetWheelSpeeds(0, 0);
    robot_.Advance(0.5);
  }

  sim::Pose2 pose() const { return plant_.pose(); }
  double now_s() const { return now_s_; }
  WaypointController& controller() { return controller_; }
  KinematicPlant& plant() { return plant_; }

 private:
  KinematicPlant plant_;
  SimulatedDiffDriveRobot robot_;
  WaypointController controller_;
  sim::Random jitter_;
  double now_s_ = 100.0;  // not zero: nothing may assume the clock starts there
  double start_s_ = 100.0;
};

sim::Vec2 Ahead(const sim::Pose2& pose, double distance_m, double turn_rad = 0.0) {
  return {pose.x_m + distance_m * std::cos(pose.heading_rad + turn_rad),
          pose.y_m + distance_m * std::sin(pose.heading_rad + turn_rad)};
}

TEST(WaypointControllerTest, ReachesTargetsWithin1CmFromManyStartPoses) {
  sim::Random random(77);
  for (int trial = 0; trial < 100; ++trial) {
    const sim::Pose2 start{random.Uniform(-0.4, 0.4), random.Uniform(-0.2, 0.2), random.Uniform(-3.1, 3.1)};
    std::vector<sim::Vec2> waypoints = {start.position()};
    const int legs = 1 + trial % 3;
    for (int leg = 0; leg < legs; ++leg)
      waypoints.push_back({random.Uniform(-0.45, 0.45), random.Uniform(-0.22, 0.22)});
    Loop loop(start, trial);
    const ControlOutcome outcome = loop.Run(waypoints, false);
    ASSERT_EQ(outcome, ControlOutcome::kReached) << "trial " << trial << " ended " << ControlOutcomeName(outcome);
    EXPECT_LT(sim::Distance(loop.pose().position(), waypoints.back()), 0.01 + 0.002) << "trial " << trial;  // + jitter
    loop.Settle();
    EXPECT_LT(sim::Distance(loop.pose().position(), waypoints.back()), 0.015) << "trial " << trial << " after settling";
    // Well within the timeout: about the path at the top speed, plus the turns.
    EXPECT_LT(loop.controller().elapsed_s(loop.now_s()), 5.0 + 8.0 * legs) << "trial " << trial;
  }
}

TEST(WaypointControllerTest, TurnsInPlaceFirstThenDrives) {
  const sim::Pose2 start{0.0, 0.0, 0.0};
  Loop loop(start, 1);
  loop.controller().Start({start.position(), {0.0, 0.3}}, false, loop.now_s());  // a quarter turn to the left
  while (loop.controller().phase() == ControlPhase::kTurning) {
    ASSERT_EQ(loop.Step().outcome, ControlOutcome::kActive);
    EXPECT_LT(sim::Distance(loop.pose().position(), start.position()), 0.003);
  }
  EXPECT_NEAR(loop.pose().heading_rad, std::numbers::pi / 2, 0.15);
  while (true) {
    const double to_goal_m = sim::Distance(loop.pose().position(), {0.0, 0.3});
    const ControlCommand command = loop.Step();
    if (command.outcome != ControlOutcome::kActive) break;
    EXPECT_LT(std::abs(loop.pose().x_m), 0.02);  // along the segment
    const double forward_m_per_s = (command.wheels.left_m_per_s + command.wheels.right_m_per_s) / 2;
    if (to_goal_m < 0.02) {
      EXPECT_LT(forward_m_per_s, 0.15 * 0.3) << "slower near the goal";
    }
    if (to_goal_m > 0.1) {
      EXPECT_NEAR(forward_m_per_s, 0.15, 0.03) << "top speed away from it";
    }
  }
  EXPECT_EQ(loop.controller().outcome(), ControlOutcome::kReached);
  EXPECT_NEAR(loop.controller().distance_driven_m(), 0.3, 0.03);
}

TEST(WaypointControllerTest, TurnsInPlaceAgainPastAHeadingErrorOf30Degrees) {
  const sim::Pose2 start{-0.3, 0.0, 0.0};
  Loop loop(start, 8);
  loop.controller().Start({start.position(), {0.3, 0.0}}, false, loop.now_s());
  while (loop.controller().phase() == ControlPhase::kTurning) loop.Step();
  for (int i = 0; i < 15; ++i) loop.Step();
  ASSERT_EQ(loop.controller().phase(), ControlPhase::kDriving);
  // Knocked 20° off course: corrected while driving.
  sim::Pose2 knocked = loop.pose();
  knocked.heading_rad += 0.35;
  loop.plant().set_pose(knocked);
  loop.Step();
  EXPECT_EQ(loop.controller().phase(), ControlPhase::kDriving);
  // Knocked 60° off course: stops and turns in place.
  knocked = loop.pose();
  knocked.heading_rad += 1.05;
  loop.plant().set_pose(knocked);
  loop.Step();
  EXPECT_EQ(loop.controller().phase(), ControlPhase::kTurning);
  for (int i = 0; i < 6; ++i) loop.Step();  // the latency and the braking
  const sim::Vec2 turned_at = loop.pose().position();
  while (loop.controller().phase() == ControlPhase::kTurning) loop.Step();
  EXPECT_LT(sim::Distance(turned_at, loop.pose().position()), 0.005);
  while (loop.Step().outcome == ControlOutcome::kActive) {
  }
  EXPECT_EQ(loop.controller().outcome(), ControlOutcome::kReached);
}

TEST(WaypointControllerTest, BacksUpTheLastSegmentWhenThePlanSaysSo) {
  // The planner backs up when the target is closer than the robot's radius: the last waypoint is
  // behind the robot, which keeps facing the target.
  const sim::Pose2 start{0.1, 0.05, 0.7};
  Loop loop(start, 2);
  const sim::Vec2 behind = Ahead(start, -0.04);
  EXPECT_EQ(loop.Run({start.position(), behind}, true), ControlOutcome::kReached);
  EXPECT_LT(std::abs(sim::HeadingDifference(loop.pose().heading_rad, start.heading_rad)), 0.2);
  EXPECT_LT(sim::Distance(loop.pose().position(), behind), 0.012);
}

TEST(WaypointControllerTest, FollowsABentPathThroughItsWaypoints) {
  const sim::Pose2 start{-0.4, -0.2, 0.0};
  const std::vector<sim::Vec2> path = {start.position(), {0.0, -0.2}, {0.0, 0.2}, {0.4, 0.2}};
  Loop loop(start, 3);
  loop.controller().Start(path, false, loop.now_s());
  double worst_m = 0.0;
  while (loop.Step().outcome == ControlOutcome::kActive) {
    const sim::Vec2 p = loop.pose().position();
    const double off_first = std::abs(p.y_m + 0.2) + std::max(0.0, p.x_m);
    const double off_second = std::abs(p.x_m) + std::max(0.0, std::abs(p.y_m) - 0.2);
    const double off_third = std::abs(p.y_m - 0.2) + std::max(0.0, -p.x_m);
    worst_m = std::max(worst_m, std::min({off_first, off_second, off_third}));
  }
  EXPECT_EQ(loop.controller().outcome(), ControlOutcome::kReached);
  EXPECT_LT(worst_m, 0.03);
}

TEST(WaypointControllerTest, ABlockedRobotIsFlagged) {
  const sim::Pose2 start{0.0, 0.0, 0.0};
  Loop loop(start, 4, [](const sim::Pose2& pose) { return pose.x_m > 0.1; });  // a wall 0.1 m ahead
  const ControlOutcome outcome = loop.Run({start.position(), {0.3, 0.0}}, false);
  EXPECT_EQ(outcome, ControlOutcome::kBlocked);
  // 0.1 m at 0.15 m/s, then blocked_after_s of no progress.
  EXPECT_LT(loop.controller().elapsed_s(loop.now_s()), 0.1 / 0.15 + 1.5 + 0.5);
  EXPECT_GT(loop.pose().x_m, 0.098);
}

TEST(WaypointControllerTest, TheTimeoutFires) {
  const sim::Pose2 start{-0.45, 0.0, 0.0};
  WaypointControllerOptions options;
  options.timeout_s = 2.0;
  Loop loop(start, 5, {}, options);
  EXPECT_EQ(loop.Run({start.position(), {0.45, 0.0}}, false), ControlOutcome::kTimedOut);
  EXPECT_NEAR(loop.controller().elapsed_s(loop.now_s()), 2.0, 2 * kCameraPeriod_s);
  EXPECT_GT(loop.pose().x_m, -0.2);  // it drove until then
}

TEST(WaypointControllerTest, StopsOnRequestWithZeroSpeeds) {
  const sim::Pose2 start{0.0, 0.0, 0.0};
  Loop loop(start, 6);
  loop.controller().Start({start.position(), {0.4, 0.0}}, false, loop.now_s());
  for (int i = 0; i < 20; ++i) ASSERT_EQ(loop.Step().outcome, ControlOutcome::kActive);
  loop.controller().RequestStop();
  const ControlCommand command = loop.Step();
  EXPECT_EQ(command.outcome, ControlOutcome::kStopped);
  EXPECT_EQ(command.wheels, (WheelSpeeds{0.0, 0.0}));
  EXPECT_EQ(loop.Step().outcome, ControlOutcome::kStopped);  // and stays stopped
}

TEST(WaypointControllerTest, AStalePoseStopsTheWheelsUntilAFreshOneComes) {
  const sim::Pose2 start{0.0, 0.0, 0.0};
  Loop loop(start, 7);
  loop.controller().Start({start.position(), {0.3, 0.0}}, false, loop.now_s());
  for (int i = 0; i < 10; ++i) loop.Step();
  // Poses 0.6 s old for 3 s: longer than blocked_after_s, which must not count the wait.
  for (int i = 0; i < 90; ++i) {
    const ControlCommand command = loop.Step(0.6);
    EXPECT_TRUE(command.pose_stale);
    EXPECT_EQ(command.outcome, ControlOutcome::kActive);
    EXPECT_EQ(command.wheels, (WheelSpeeds{0.0, 0.0}));
  }
  const double held_x_m = loop.pose().x_m;
  for (int i = 0; i < 10; ++i) loop.Step(0.6);
  EXPECT_NEAR(loop.pose().x_m, held_x_m, 1e-9);  // the robot stands still
  while (loop.Step().outcome == ControlOutcome::kActive) {
  }
  EXPECT_EQ(loop.controller().outcome(), ControlOutcome::kReached);
}

TEST(WaypointControllerTest, StartsFromTheMirrorsActionPlan) {
  sim::ActionPlan plan;
  plan.waypoints_m = {{0.0, 0.0}, {-0.03, 0.0}};
  plan.backs_up_to_last_waypoint = true;
  Loop loop({0.0, 0.0, 0.0}, 9);
  loop.controller().Start(plan, loop.now_s());
  while (loop.Step().outcome == ControlOutcome::kActive) {
  }
  EXPECT_EQ(loop.controller().outcome(), ControlOutcome::kReached);
  EXPECT_LT(std::abs(loop.pose().heading_rad), 0.2);  // backed up, facing as before
}

TEST(WaypointControllerTest, ASingleWaypointIsReachedAtOnceAndNoneIsAnError) {
  WaypointController controller(kLimits);
  controller.Start({{0.1, 0.1}}, false, 0.0);
  EXPECT_EQ(controller.Update({0.1, 0.1, 0.0}, 0.0, 0.0).outcome, ControlOutcome::kReached);
  EXPECT_THROW(controller.Start({}, false, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace sam::bridge
