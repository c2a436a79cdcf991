#include "server/sim/world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "server/sim/constants.h"
#include "tests/server/sim/scenes.h"

namespace sam::sim {
namespace {

// Aims the drive 5 mm ahead of the robot every step, as the movement primitive does (1 mm per step).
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
  const int steps = DriveForward(world, 400, true);
  EXPECT_LT(steps, 400) << "the wall was never touched";
  EXPECT_TRUE(world.RobotTouchesObstacle());
  // Keep pushing: the 10 N drive cannot move the wall, the blade stays at the wall.
  DriveForward(world, 100, false);
  const Pose2 pose = world.RobotPose();
  EXPECT_LT(pose.x_m + kRobotFrontEdge_m, 0.5 + 0.003);
  EXPECT_GT(pose.x_m + kRobotFrontEdge_m, 0.5 - 0.01);
  EXPECT_NEAR(pose.y_m, 0.0, 0.005);
  EXPECT_TRUE(world.RobotTouchesObstacle());
}

TEST(World, CubeInTheWayIsPushedAndIsNoObstacle) {
  Random random(0);
  World world(testing::EmptyRoom(Pose2{-0.3, 0.0, 0.0}, {Pose2{-0.15, 0.0, 0.3}}));
  world.SettleUntilStill(kActionPhysicsStepLimit, random);
  const double cube_start_x = world.CubePose(0).pose.x_m;
  DriveForward(world, 300, false);  // 0.3 m at 1 mm per step
  EXPECT_FALSE(world.RobotTouchesObstacle());
  const BodyPose3 cube = world.CubePose(0);
  EXPECT_GT(cube.pose.x_m - cube_start_x, 0.15) << "the cube was pushed ahead of the blade";
  EXPECT_GT(cube.pose.x_m, world.RobotPose().x_m + kRobotFrontEdge_m);
  EXPECT_NEAR(cube.z_m, kCubeWidth_m / 2, 0.005) << "the cube stays on the floor";
}

TEST(World, ColumnStopsTheRobot) {
  World world(testing::EmptyRoom(Pose2{-0.3, 0.0, 0.0}, {}, {testing::Column(0.0, 0.0)}));
  DriveForward(world, 500, false);
  EXPECT_TRUE(world.RobotTouchesObstacle());
  EXPECT_LT(world.RobotPose().x_m + kRobotFrontEdge_m, -0.05 + 0.003);
}

// The authors' drive: pybullet's fixed constraint corrects a fifth of its error per physics
// step, so a target 15 degrees or 5 mm ahead of the current pose turns the robot 3 degrees or
// moves it 1 mm per step (measured on their environment, driving their robot straight with a probe script).
TEST(World, ATargetFifteenDegreesAheadTurnsTheRobotThreeDegreesPerStep) {
  World world(testing::EmptyRoom(Pose2{0.0, 0.0, 0.0}, {}));
  for (int k = 0; k < 20; ++k) {
    const Pose2 before = world.RobotPose();
    world.Step(Pose2{before.x_m, before.y_m, before.heading_rad + kTurnStep_rad}, kRobotDriveForce_N);
    const Pose2 after = world.RobotPose();
    EXPECT_NEAR(HeadingDifference(before.heading_rad, after.heading_rad), DegreesToRadians(3.0), DegreesToRadians(0.05))
        << "step " << k;
    EXPECT_NEAR(Distance(before.position(), after.position()), 0.0, 0.0002) << "step " << k;
  }
}

// From rest on the floor, the first physics step moves a little less (here 0.79 mm; the authors:
// 0.89-0.99 mm in three SmallEmpty starts), then the drive moves it exactly 1 mm a step.
TEST(World, ATargetFiveMillimetresAheadMovesTheRobotOneMillimetrePerStep) {
  World world(testing::EmptyRoom(Pose2{-0.3, 0.0, 0.0}, {}));
  Random random(0);
  world.SettleUntilStill(kActionPhysicsStepLimit, random);
  for (int k = 0; k < 50; ++k) {
    const Pose2 before = world.RobotPose();
    world.Step(Pose2{before.x_m + kMoveStep_m, before.y_m, before.heading_rad}, kRobotDriveForce_N);
    const double moved_m = world.RobotPose().x_m - before.x_m;
    if (k == 0) {
      EXPECT_GT(moved_m, 0.0007);
      EXPECT_LE(moved_m, 0.00105);
    } else {
      EXPECT_NEAR(moved_m, 0.001, 0.00005) << "step " << k;
    }
  }
  EXPECT_NEAR(world.RobotPose().y_m, 0.0, 1e-4);
}

// The authors' starts may put the robot inside a column. Pushed down by the column and held up by
// the floor, it stays wedged there, as theirs does (docs/SIMULATION.md, "Starts"): settling leaves
// it in place, pressed into the floor, and the drive cannot move it.
TEST(World, ARobotDrawnIntoAColumnStaysWedgedBetweenTheColumnAndTheFloor) {
  const Vec2 drawn{-0.18, 0.0};
  World world(testing::EmptyRoom(Pose2{drawn.x_m, drawn.y_m, 2.5}, {}, {testing::Column(-0.2, 0.0)}));
  Random random(0);
  world.SettleUntilStill(kActionPhysicsStepLimit, random);
  EXPECT_LT(Distance(world.RobotPose().position(), drawn), 0.005);
  EXPECT_LT(world.RobotHeight_m(), -0.002) << "pressed into the floor";
  double moved_m = 0.0;
  for (int k = 0; k < 20; ++k) {
    const Pose2 before = world.RobotPose();
    world.Step(Pose2{before.x_m + kMoveStep_m * std::cos(before.heading_rad),
                     before.y_m + kMoveStep_m * std::sin(before.heading_rad), before.heading_rad},
               kRobotDriveForce_N);
    moved_m += Distance(world.RobotPose().position(), before.position());
  }
  EXPECT_LT(moved_m, 0.002) << "20 physics steps of driving ahead, free, move 20 mm";
}

TEST(World, ACubeAtRestSleepsAndWakesWhenPushed) {
  Random random(0);
  World world(testing::EmptyRoom(Pose2{-0.3, 0.0, 0.0}, {Pose2{0.0, 0.0, 0.0}}));
  world.SettleUntilStill(kActionPhysicsStepLimit, random);
  const Pose2 hold = world.RobotPose();
  for (int k = 0; k < 60; ++k) world.Step(hold, kRobotDriveForce_N);
  EXPECT_EQ(world.CubesAwake(), 0) << "a cube at rest for 0.25 s sleeps";
  const double cube_start_x = world.CubePose(0).pose.x_m;
  DriveForward(world, 350, false);
  EXPECT_GT(world.CubePose(0).pose.x_m - cube_start_x, 0.05) << "the robot woke the sleeping cube and pushed it";
}

TEST(World, SetAndRemoveCubes) {
  Random random(0);
  World world(testing::EmptyRoom(Pose2{-0.3, 0.0, 0.0}, {Pose2{0.1, 0.1, 0.0}, Pose2{0.2, -0.1, 0.0}}));
  ASSERT_EQ(world.num_cubes(), 2);
  world.SetCubePose(1, Pose2{0.3, 0.15, 0.5});
  EXPECT_NEAR(world.CubePose(1).pose.x_m, 0.3, 1e-6);
  EXPECT_NEAR(world.CubePose(1).pose.heading_rad, 0.5, 1e-6);
  world.RemoveCube(0);
  EXPECT_TRUE(world.CubeRemoved(0));
  EXPECT_FALSE(world.CubeRemoved(1));
  world.SettleUntilStill(kActionPhysicsStepLimit, random);
  EXPECT_NEAR(world.CubePose(1).pose.x_m, 0.3, 1e-3);
}

TEST(World, SettlingStopsOnceEverythingIsStill) {
  Random random(0);
  World world(testing::EmptyRoom(Pose2{-0.3, 0.0, 0.0}, {Pose2{0.1, 0.1, 0.0}}));
  const int steps = world.SettleUntilStill(kActionPhysicsStepLimit, random);
  EXPECT_LT(steps, 50);
}

}  // namespace
}  // namespace sam::sim
