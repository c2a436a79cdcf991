#include "robot_bridge/fake_world/simulated_diff_drive_robot.h"

#include <cmath>

#include <gtest/gtest.h>

#include "robot_bridge/fake_world/kinematic_plant.h"

namespace sam::bridge {
namespace {

const RobotLimits kLimits{.max_wheel_speed_m_per_s = 0.15,
                          .max_turn_rate_rad_per_s = 2.0,
                          .max_wheel_acceleration_m_per_s2 = 1.0,
                          .track_width_m = 0.06};
constexpr SimulatedRobotOptions kExact{.command_latency_s = 0.0, .wheel_speed_noise_m_per_s = 0.0, .seed = 0};

TEST(SimulatedDiffDriveRobotTest, DrivesStraightAtTheCommandedSpeedAfterAccelerating) {
  KinematicPlant plant({0.0, 0.0, 0.0});
  SimulatedDiffDriveRobot robot("sim", kLimits, kExact, plant);
  robot.SetWheelSpeeds(0.1, 0.1);
  robot.Advance(0.05);  // accelerating at 1 m/s^2: 0.05 m/s after 0.05 s
  EXPECT_NEAR(robot.wheel_speeds().left_m_per_s, 0.05, 1e-9);
  robot.Advance(0.95);
  EXPECT_NEAR(robot.wheel_speeds().right_m_per_s, 0.1, 1e-9);
  // 0.1 s to reach 0.1 m/s covers 5 mm, then 0.9 s at 0.1 m/s.
  EXPECT_NEAR(robot.pose().x_m, 0.005 + 0.09, 1e-9);
  EXPECT_NEAR(robot.pose().y_m, 0.0, 1e-12);
  EXPECT_NEAR(robot.time_s(), 1.0, 1e-12);
}

TEST(SimulatedDiffDriveRobotTest, TurnsInPlaceAtTwiceTheWheelSpeedOverTheTrackWidth) {
  KinematicPlant plant({0.2, 0.1, 0.0});
  SimulatedDiffDriveRobot robot("sim", {.max_wheel_acceleration_m_per_s2 = 10.0, .track_width_m = 0.06}, kExact, plant);
  robot.SetWheelSpeeds(-0.03, 0.03);  // 1 rad/s
  robot.Advance(0.5);
  EXPECT_NEAR(robot.pose().heading_rad, 0.5 - 0.5 * 0.003, 2e-3);  // less half the 3 ms ramp
  EXPECT_NEAR(robot.pose().x_m, 0.2, 1e-9);
  EXPECT_NEAR(robot.pose().y_m, 0.1, 1e-9);
}

TEST(SimulatedDiffDriveRobotTest, CommandsTakeEffectAfterTheLatency) {
  KinematicPlant plant({0.0, 0.0, 0.0});
  SimulatedDiffDriveRobot robot("sim", kLimits, {.command_latency_s = 0.1, .wheel_speed_noise_m_per_s = 0.0}, plant);
  robot.SetWheelSpeeds(0.1, 0.1);
  robot.Advance(0.095);
  EXPECT_EQ(robot.pose().x_m, 0.0);
  robot.Advance(0.5);
  EXPECT_GT(robot.pose().x_m, 0.03);
  robot.Stop("test");
  const double at_stop_m = robot.pose().x_m;
  robot.Advance(0.1);  // still driving during the latency
  EXPECT_NEAR(robot.pose().x_m - at_stop_m, 0.01, 1e-9);
  robot.Advance(0.5);  // then braking at 1 m/s^2 for 0.1 s
  EXPECT_NEAR(robot.pose().x_m - at_stop_m, 0.01 + 0.005, 1e-9);
  EXPECT_EQ(robot.wheel_speeds(), (WheelSpeeds{0.0, 0.0}));
}

TEST(SimulatedDiffDriveRobotTest, WheelSpeedsAreClampedToTheLimit) {
  KinematicPlant plant({0.0, 0.0, 0.0});
  SimulatedDiffDriveRobot robot("sim", kLimits, kExact, plant);
  robot.SetWheelSpeeds(1.0, -1.0);
  robot.Advance(1.0);
  EXPECT_NEAR(robot.wheel_speeds().left_m_per_s, 0.15, 1e-12);
  EXPECT_NEAR(robot.wheel_speeds().right_m_per_s, -0.15, 1e-12);
}

TEST(SimulatedDiffDriveRobotTest, NoiseComesFromTheSeed) {
  const auto drive = [](std::uint64_t seed) {
    KinematicPlant plant({0.0, 0.0, 0.0});
    SimulatedDiffDriveRobot robot("sim", kLimits,
                                  {.command_latency_s = 0.0, .wheel_speed_noise_m_per_s = 0.01, .seed = seed}, plant);
    robot.SetWheelSpeeds(0.1, 0.1);
    robot.Advance(2.0);
    return robot.pose();
  };
  EXPECT_EQ(drive(3), drive(3));
  EXPECT_NE(drive(3), drive(4));
  const sim::Pose2 noisy = drive(3);
  EXPECT_NE(noisy.y_m, 0.0);
  EXPECT_NEAR(noisy.x_m, 0.195, 0.02);
}

TEST(SimulatedDiffDriveRobotTest, FromItsConfig) {
  KinematicPlant plant({0.0, 0.0, 0.0});
  RobotConfig config;
  config.name = "sim-7";
  config.limits.max_wheel_speed_m_per_s = 0.05;
  config.simulated = kExact;
  SimulatedDiffDriveRobot robot(config, plant);
  EXPECT_EQ(robot.name(), "sim-7");
  robot.SetWheelSpeeds(0.2, 0.2);
  robot.Advance(1.0);
  EXPECT_NEAR(robot.wheel_speeds().left_m_per_s, 0.05, 1e-12);
}

TEST(KinematicPlantTest, StopsAtTheLastFreePoseBeforeABlockedOne) {
  KinematicPlant plant({0.0, 0.0, 0.0}, [](const sim::Pose2& pose) { return pose.x_m > 0.1; });
  plant.Drive(0.1, 0.0, 0.5);
  EXPECT_FALSE(plant.blocked());
  EXPECT_NEAR(plant.pose().x_m, 0.05, 1e-12);
  plant.Drive(0.1, 0.0, 1.0);
  EXPECT_TRUE(plant.blocked());
  EXPECT_LE(plant.pose().x_m, 0.1);
  EXPECT_GT(plant.pose().x_m, 0.099);
  plant.Drive(0.0, 1.0, 0.5);  // it can still turn
  EXPECT_FALSE(plant.blocked());
  EXPECT_NEAR(plant.pose().heading_rad, 0.5, 1e-9);
}

TEST(KinematicPlantTest, DrivesArcs) {
  KinematicPlant plant({0.0, 0.0, 0.0});
  plant.Drive(0.1 * std::numbers::pi / 2, std::numbers::pi / 2, 1.0);  // a quarter circle of radius 0.1
  EXPECT_NEAR(plant.pose().x_m, 0.1, 1e-9);
  EXPECT_NEAR(plant.pose().y_m, 0.1, 1e-9);
  EXPECT_NEAR(plant.pose().heading_rad, std::numbers::pi / 2, 1e-9);
}

}  // namespace
}  // namespace sam::bridge
