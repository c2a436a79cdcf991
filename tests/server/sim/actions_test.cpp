#include "server/sim/actions.h"

#include <gtest/gtest.h>

#include <cmath>

#include "server/sim/constants.h"
#include "server/sim/path_simplification.h"

namespace sam::sim {
namespace {

TEST(Actions, PixelDecodingMatchesTheSpec) {
  const EnvConfig config = PresetConfig("LargeColumns");
  const Pose2 robot{0.1, -0.05, 0.3};
  for (int row : {0, 10, 24, 47, 48, 60, 95}) {
    for (int col : {0, 13, 48, 70, 95}) {
      const double x_right = -0.5 + col / 96.0, y_forward = 0.5 - row / 96.0;
      const double turn = std::atan2(-x_right, y_forward), distance = std::hypot(x_right, y_forward);
      const double heading = robot.heading_rad + turn;
      Vec2 expected{robot.x_m + distance * std::cos(heading), robot.y_m + distance * std::sin(heading)};
      if (std::abs(expected.x_m) > 0.5 || std::abs(expected.y_m) > 0.5) continue;  // clamping is tested below
      const Vec2 target = DecodeBladeTarget(config, row * 96 + col, robot);
      EXPECT_NEAR(target.x_m, expected.x_m, 1e-12) << row << "," << col;
      EXPECT_NEAR(target.y_m, expected.y_m, 1e-12) << row << "," << col;
      // The same point, written as the robot-frame offset rotated into the room.
      EXPECT_NEAR(target.x_m, robot.x_m + y_forward * std::cos(0.3) + x_right * std::sin(0.3), 1e-12);
      EXPECT_NEAR(target.y_m, robot.y_m + y_forward * std::sin(0.3) - x_right * std::cos(0.3), 1e-12);
    }
  }
  EXPECT_EQ(NumActions(config), 9216);
}

TEST(Actions, TargetsBeyondTheWallAreClampedAlongTheMove) {
  const EnvConfig config = PresetConfig("SmallEmpty");
  const Pose2 robot{0.3, 0.15, 0.0};
  // Pixel (0, 95): 0.5 m ahead and ~0.49 m to the right; y = 0.15 - 0.49 stays in, x = 0.8 does not.
  const Vec2 target = DecodeBladeTarget(config, 0 * 96 + 95, robot);
  EXPECT_NEAR(target.x_m, 0.5, 1e-12);
  const double x_right = -0.5 + 95 / 96.0, y_forward = 0.5;
  const double ratio = (0.5 - 0.3) / y_forward;
  EXPECT_NEAR(target.y_m, 0.15 - ratio * x_right, 1e-12) << "shrunk along the direction of the move";
}

TEST(Actions, SteeringCommandsAndFixedStep) {
  EnvConfig steering = PresetConfig("SmallEmpty");
  steering.use_steering_commands = true;
  steering.steering_commands_num_turns = 18;
  steering.fixed_step_size = 0.25;
  EXPECT_EQ(NumActions(steering), 18);
  const Pose2 robot{-0.1, 0.0, 0.2};
  for (int k = 0; k < 18; ++k) {
    const double heading = 0.2 + DegreesToRadians(90.0 - 20.0 * k);
    const double d = 0.25 + kRobotRadius_m;
    Vec2 expected{robot.x_m + d * std::cos(heading), robot.y_m + d * std::sin(heading)};
    if (std::abs(expected.x_m) > 0.5 || std::abs(expected.y_m) > 0.25) continue;
    const Vec2 target = DecodeBladeTarget(steering, k, robot);
    EXPECT_NEAR(target.x_m, expected.x_m, 1e-12) << k;
    EXPECT_NEAR(target.y_m, expected.y_m, 1e-12) << k;
  }

  EnvConfig fixed = PresetConfig("SmallEmpty");
  fixed.fixed_step_size = 0.25;
  const Pose2 origin{0.0, 0.0, 0.0};
  const Vec2 ahead =
      DecodeBladeTarget(fixed, 47 * 96 + 48, origin);  // a pixel just ahead: same direction, fixed length
  EXPECT_NEAR(ahead.x_m, 0.25 + kRobotRadius_m, 1e-12);
  EXPECT_NEAR(ahead.y_m, 0.0, 1e-12);
}

TEST(Actions, SteeringCommandNearestInvertsSteeringTurn) {
  for (int turns : {1, 4, 18, 360}) {
    for (int action = 0; action < turns; ++action) {
      EXPECT_EQ(SteeringCommandNearest(SteeringTurn_rad(action, turns), turns), action) << turns;
      EXPECT_EQ(SteeringCommandNearest(SteeringTurn_rad(action, turns) + 2 * M_PI, turns), action) << turns;
    }
  }
  EXPECT_EQ(SteeringCommandNearest(0.0, 4), 1);         // straight ahead
  EXPECT_EQ(SteeringCommandNearest(-M_PI / 2, 4), 2);   // right
  EXPECT_DOUBLE_EQ(SteeringTurn_rad(0, 18), M_PI / 2);  // command 0: a quarter turn left
}

TEST(Actions, LastWaypointIsPulledBackByTheRobotRadius) {
  const EnvConfig config = [] {
    EnvConfig c = PresetConfig("SmallEmpty");
    c.use_shortest_path_movement = false;
    return c;
  }();
  const MapGeometry geometry(1.0, 0.5);
  ConfigurationSpace cspace(geometry, 1.0, 0.5);
  const Pose2 robot{0.0, 0.0, 0.0};
  const Waypoints far = PlanWaypoints(config, robot, Vec2{0.3, 0.0}, cspace, nullptr);
  ASSERT_EQ(far.positions.size(), 2u);
  EXPECT_NEAR(far.positions[1].x_m, 0.3 - kRobotRadius_m, 1e-12);
  EXPECT_EQ(far.last_move_sign, 1);
  const Waypoints near = PlanWaypoints(config, robot, Vec2{0.03, 0.0}, cspace, nullptr);
  EXPECT_NEAR(near.positions[1].x_m, 0.03 - kRobotRadius_m, 1e-12) << "backs up for a target closer than the radius";
  EXPECT_EQ(near.last_move_sign, -1);
}

TEST(Actions, ShortestPathMovementGoesAroundSeenObstacles) {
  const EnvConfig config = PresetConfig("SmallEmpty");
  const MapGeometry geometry(1.0, 0.5);
  ConfigurationSpace cspace(geometry, 1.0, 0.5);
  // A seen wall segment at x = 0 from y = -0.25 to y = 0.1 blocks the straight line.
  std::vector<Pixel> wall;
  for (double y = -0.25; y <= 0.1; y += 0.005) wall.push_back(geometry.PositionToPixel({0.0, y}));
  cspace.AddOccupiedPixels(wall);
  const Pose2 robot{-0.3, -0.1, 0.0};
  ShortestPathField field;
  field.Compute(cspace.free(), cspace.NearestFree(geometry.PositionToPixel(robot.position())));
  const Vec2 target{0.3, -0.1};
  const Waypoints plan = PlanWaypoints(config, robot, target, cspace, &field);
  EXPECT_FALSE(plan.straight_line);
  ASSERT_GE(plan.positions.size(), 3u);
  EXPECT_EQ(plan.positions.front(), robot.position());
  // Interior waypoints pass above the wall's end, and consecutive waypoints see each other.
  double highest_y = -1;
  for (std::size_t k = 1; k + 1 < plan.positions.size(); ++k) highest_y = std::max(highest_y, plan.positions[k].y_m);
  EXPECT_GT(highest_y, 0.1);
  for (std::size_t k = 2; k + 1 < plan.positions.size(); ++k) {
    EXPECT_TRUE(LineIsFree(cspace.free(), geometry.PositionToPixel(plan.positions[k - 1]),
                           geometry.PositionToPixel(plan.positions[k])));
  }
  // Without the wall the straight line is taken.
  ConfigurationSpace open(geometry, 1.0, 0.5);
  ShortestPathField open_field;
  open_field.Compute(open.free(), open.NearestFree(geometry.PositionToPixel(robot.position())));
  EXPECT_TRUE(PlanWaypoints(config, robot, target, open, &open_field).straight_line);
}

}  // namespace
}  // namespace sam::sim
