// The fake world's parts: the physics plant drives the simulation's robot (walls stop it), frames
// advance the world on its clock, and cubes in the receptacle are taken away after an action.
#include "robot_bridge/fake_world/fake_world.h"

#include <gtest/gtest.h>

#include "robot_bridge/fake_world/physics_plant.h"
#include "robot_bridge/stations/mirror_table.h"
#include "server/sim/constants.h"
#include "tests/robot_bridge/stations/small_empty_table.h"

namespace sam::bridge {
namespace {

sim::ExplicitScene Table(const sim::Pose2& robot, std::vector<sim::Pose2> cubes) {
  return testing::SmallEmptyTable(robot, std::move(cubes));
}

TEST(PhysicsPlant, DrivesTheSimulatedRobotAtItsVelocitiesAndWallsStopIt) {
  sim::Environment world(sim::PresetConfig("SmallEmpty"));
  world.ResetToScene(Table({0.0, 0.0, 0.0}, {{-0.3, -0.15, 0.0}}));
  PhysicsPlant plant(world);
  // Drives come in pieces smaller than a physics step; they add up.
  for (int k = 0; k < 2 * 240; ++k) plant.Drive(0.1, 0.0, sim::kPhysicsTimeStep_s / 2);
  EXPECT_NEAR(plant.pose().x_m, 0.1, 0.01);
  EXPECT_NEAR(plant.pose().y_m, 0.0, 0.005);
  for (int k = 0; k < 240; ++k) plant.Drive(0.0, 1.0, sim::kPhysicsTimeStep_s);
  EXPECT_NEAR(plant.pose().heading_rad, 1.0, 0.1);
  // Into the top wall (y = 0.25) for 5 s: stopped by it.
  for (int k = 0; k < 5 * 240; ++k) plant.Drive(0.15, 0.0, sim::kPhysicsTimeStep_s);
  EXPECT_LT(plant.pose().y_m, 0.25 - 0.02);
}

TEST(FakeWorld, EachFrameAdvancesTheClockAndTheRobotObeysItsWheels) {
  SimulatedClock clock;
  FakeWorldOptions options;
  options.frames_per_s = 20.0;
  FakeWorld world(sim::PresetConfig("SmallEmpty"), options, clock);
  world.SetNextTable(Table({-0.2, 0.0, 0.0}, {{0.3, -0.15, 0.0}}));
  world.BeginEpisode();
  world.robot().SetWheelSpeeds(0.1, 0.1);
  CameraFrame frame;
  for (int k = 0; k < 20; ++k) frame = world.NextFrame();
  EXPECT_NEAR(clock.now_s(), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(frame.stamp_s, clock.now_s());
  EXPECT_EQ(frame.bgr.size(), world.station().intrinsics.image_size);
  // 1 s at 0.1 m/s, less the latency and the acceleration ramp.
  EXPECT_NEAR(world.world().Scene()->robot.x_m, -0.2 + 0.1 * (1.0 - 0.05 - 0.05), 0.01);
}

TEST(FakeWorld, CubesInTheReceptacleAreTakenAwayAfterTheAction) {
  SimulatedClock clock;
  FakeWorld world(sim::PresetConfig("SmallEmpty"), FakeWorldOptions{}, clock);
  world.SetNextTable(Table({-0.2, 0.0, 0.0}, {{0.43, 0.18, 0.0}, {0.0, 0.1, 0.0}}));
  world.BeginEpisode();
  world.EndAction();
  const sim::SceneSnapshot scene = *world.world().Scene();
  EXPECT_TRUE(scene.cubes[0].removed);
  EXPECT_FALSE(scene.cubes[1].removed);
}

}  // namespace
}  // namespace sam::bridge
