#include "server/sim/world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "server/sim/constants.h"
#include "tests/sim/scenes.h"

namespace sam::sim {
namespace {

// Advances the drive target 5 mm per step along the robot's heading, as the movement primitive does.
int DriveForward(World& world, int steps, bool stop_on_contact) {
  for (int k = 0; k < steps; ++k) {
    Pose2 target = world.RobotPose();
    target.x_m += kMoveStep_m * std::cos(target.heading_rad);
    target.y_m += kMoveStep_m * std::sin(target.heading_rad);
    world.Step(target, kRobotDriveForce_N);
    if (stop_on_contact && world.RobotTouchesObstacle()) return k + 1;
  }
  return steps;
}

TEST(World, RobotDrivenAtAWallStopsAndReportsContact) {
  World world(testing::EmptyRoom(Pose2{0.2, 0.0, 0.0}, {}));
  EXPECT_FALSE(world.RobotTouchesObstacle());
  const int steps = DriveForward(world, 200, true);
  EXPECT_LT(steps, 200) << "the wall was never touched";
  EXPECT_TRUE(world.RobotTouchesObstacle());
  // Keep pushing: the 10 N drive cannot move the wall, the blade stays at the wall.
  DriveForward(world, 60, false);
  const Pose2 pose = world.RobotPose();
  EXPECT_LT(pose.x_m + kRobotFrontEdge_m, 0.5 + 0.003);
  EXPECT_GT(pose.x_m + kRobotFrontEdge_m, 0.5 - 0.01);
  EXPECT_NEAR(pose.y_m, 0.0, 0.005);
  EXPECT_TRUE(world.RobotTouchesObstacle());
}

TEST(World, CubeInTheWayIsPushedAndIsNoObstacle) {
  World world(testing::EmptyRoom(Pose2{-0.3, 0.0, 0.0}, {Pose2{-0.15, 0.0, 0.3}}));
  world.SettleUntilStill(kActionPhysicsStepLimit);
  const double cube_start_x = world.CubePose(0).pose.x_m;
  DriveForward(world, 60, false);  // 0.3 m
  EXPECT_FALSE(world.RobotTouchesObstacle());
  const BodyPose3 cube = world.CubePose(0);
  EXPECT_GT(cube.pose.x_m - cube_start_x, 0.15) << "the cube was pushed ahead of the blade";
  EXPECT_GT(cube.pose.x_m, world.RobotPose().x_m + kRobotFrontEdge_m);
  EXPECT_NEAR(cube.z_m, kCubeWidth_m / 2, 0.005) << "the cube stays on the floor";
}

TEST(World, ColumnStopsTheRobot) {
  World world(testing::EmptyRoom(Pose2{-0.3, 0.0, 0.0}, {}, {testing::Column(0.0, 0.0)}));
  DriveForward(world, 150, false);
  EXPECT_TRUE(world.RobotTouchesObstacle());
  EXPECT_LT(world.RobotPose().x_m + kRobotFrontEdge_m, -0.05 + 0.003);
}

TEST(World, TurnsInPlaceTowardsTheTargetHeading) {
  World world(testing::EmptyRoom(Pose2{0.0, 0.0, 0.0}, {}));
  for (int k = 1; k <= 6; ++k) world.Step(Pose2{0.0, 0.0, k * kTurnStep_rad}, kRobotDriveForce_N);
  world.SettleUntilStill(100);
  const Pose2 pose = world.RobotPose();
  EXPECT_NEAR(pose.heading_rad, 6 * kTurnStep_rad, DegreesToRadians(1.0));
  EXPECT_NEAR(pose.x_m, 0.0, 0.003);
  EXPECT_NEAR(pose.y_m, 0.0, 0.003);
}

TEST(World, SetAndRemoveCubes) {
  World world(testing::EmptyRoom(Pose2{-0.3, 0.0, 0.0}, {Pose2{0.1, 0.1, 0.0}, Pose2{0.2, -0.1, 0.0}}));
  ASSERT_EQ(world.num_cubes(), 2);
  world.SetCubePose(1, Pose2{0.3, 0.15, 0.5});
  EXPECT_NEAR(world.CubePose(1).pose.x_m, 0.3, 1e-6);
  EXPECT_NEAR(world.CubePose(1).pose.heading_rad, 0.5, 1e-6);
  world.RemoveCube(0);
  EXPECT_TRUE(world.CubeRemoved(0));
  EXPECT_FALSE(world.CubeRemoved(1));
  world.SettleUntilStill(kActionPhysicsStepLimit);
  EXPECT_NEAR(world.CubePose(1).pose.x_m, 0.3, 1e-3);
}

TEST(World, SettlingStopsOnceEverythingIsStill) {
  World world(testing::EmptyRoom(Pose2{-0.3, 0.0, 0.0}, {Pose2{0.1, 0.1, 0.0}}));
  const int steps = world.SettleUntilStill(kActionPhysicsStepLimit);
  EXPECT_LT(steps, 50);
}

}  // namespace
}  // namespace sam::sim
