// The fixed numbers of the world, robot, camera, maps and movement (the authors' environment's
// values; docs/SIMULATION.md), in one place.
#pragma once

#include <cmath>

namespace sam::sim {

// World
inline constexpr double kWallHeight_m = 0.10;
inline constexpr double kWallThickness_m = 1.4;
inline constexpr double kReceptacleWidth_m = 0.15;
inline constexpr double kRoundedCornerWidth_m = 0.1006834873;
inline constexpr double kColumnSide_m = 0.10;
inline constexpr double kColumnBuffer_m = 0.08;
inline constexpr double kDividerLength_m = 0.80;
inline constexpr double kDividerThickness_m = 0.05;
inline constexpr double kCubeWidth_m = 0.044;
inline constexpr double kCubeMass_kg = 0.01;
inline constexpr double kGravity_mps2 = -9.8;
inline constexpr double kPhysicsTimeStep_s = 1.0 / 240.0;

// Robot (origin between the base box and the cylinder; blade at the front of the box)
inline constexpr double kRobotHalfWidth_m = 0.03;
inline constexpr double kRobotFrontEdge_m = 0.0565;
inline const double kRobotRadius_m = std::hypot(kRobotHalfWidth_m, kRobotFrontEdge_m);
inline constexpr double kRobotHeight_m = 0.07;
inline constexpr double kRobotBoxLength_m = 0.07;
inline constexpr double kRobotBoxWidth_m = 0.06;
inline constexpr double kRobotBoxOffset_m = 0.0215;
inline constexpr double kRobotCylinderRadius_m = 0.03;
inline constexpr double kRobotCylinderOffset_m = -0.0135;
inline constexpr double kRobotMass_kg = 0.1;
inline constexpr double kRobotDriveForce_N = 10.0;
inline constexpr double kRobotSettleForce_N = 500.0;
// The fraction of its pose error the drive's constraint corrects per physics step (Bullet's
// constraint ERP, which pybullet keeps): a target 5 mm ahead moves the robot 1 mm.
inline constexpr double kDriveCorrectionPerStep = 0.2;

// Movement
inline constexpr double kMoveStep_m = 0.005;
inline const double kTurnStep_rad = 15.0 * M_PI / 180.0;
inline constexpr double kNotMovingThreshold_m = 0.0005;
inline const double kNotTurningThreshold_rad = 1.0 * M_PI / 180.0;
inline constexpr double kNonmovementDistance_m = 0.005;
inline const double kNonmovementTurn_rad = 1.0 * M_PI / 180.0;
inline constexpr int kActionPhysicsStepLimit = 800;
inline constexpr int kMapUpdatePhysicsSteps = 250;
inline constexpr int kNumSteeringCommands = 18;

// Camera
inline constexpr double kCameraHeight_m = kRobotHeight_m;
inline constexpr double kCameraPitch_deg = -30.0;
inline constexpr double kCameraVerticalFov_deg = 60.0;
inline constexpr double kCameraNear_m = 0.01;
inline constexpr double kCameraFar_m = 10.0;
inline constexpr int kCameraHeight_px = 156;
inline constexpr int kCameraWidth_px = 277;

// Object classes seen by the camera; the overhead map stores class / kMaxClass.
enum class ObjectClass : unsigned char { kNone = 0, kFloor = 1, kObstacle = 2, kReceptacle = 3, kCube = 4, kRobot = 5 };
inline constexpr double kMaxClass = 8.0;

// Maps and state
inline constexpr double kPixelsPerMeter = 96.0;
inline constexpr int kLocalMapSize_px = 96;
inline constexpr double kLocalMapWidth_m = 1.0;
inline const int kConfigurationSpaceRadius_px = static_cast<int>(std::floor(kRobotRadius_m * kPixelsPerMeter));  // 6
inline const int kThinConfigurationSpaceRadius_px =
    static_cast<int>(std::floor(kRobotHalfWidth_m * kPixelsPerMeter));  // 2

}  // namespace sam::sim
