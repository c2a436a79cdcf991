// The Bullet world of one environment, built as pybullet builds the authors' (docs/SIMULATION.md,
// "Physics"): Featherstone multibodies in a btMultiBodyDynamicsWorld with pybullet's solver settings,
// the robot held by a force-limited fixed constraint to the world that is re-aimed every physics
// step, stepped at 240 Hz.
#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include "server/sim/geometry.h"
#include "server/sim/layout.h"
#include "server/sim/physics/solver_choice.h"
#include "server/sim/random.h"

namespace sam::sim {

struct BodyPose3 {
  Pose2 pose;  // position in the plane and yaw
  double z_m = 0.0;
};

class World {
 public:
  // `solver` picks the code that solves each physics step (physics/solver_choice.h); every
  // environment uses the default, tests compare it with stock Bullet.
  explicit World(const RoomLayout& layout, physics::SolverChoice solver = physics::SolverChoice::kExtensions);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // One physics step of 1/240 s with the robot's constraint aimed at `robot_target` (on the floor)
  // with at most `max_force_N`. The constraint corrects a fifth of its error per step (Bullet's
  // constraint ERP), so a target 5 mm ahead moves the robot 1 mm.
  // Throws StepAbandonedError (environment.h) instead when the abandon flag is raised.
  void Step(const Pose2& robot_target, double max_force_N);
  void SetAbandonFlag(const std::atomic<bool>* flag) { abandon_ = flag; }

  Pose2 RobotPose() const;
  double RobotHeight_m() const;  // of the robot's origin above the floor
  // Teleports the robot (and its drive target) to `pose`; for resets and the robot bridge.
  void SetRobotPose(const Pose2& pose);

  int num_cubes() const;
  bool CubeRemoved(int index) const;
  BodyPose3 CubePose(int index) const;
  void SetCubePose(int index, const Pose2& pose);  // places the cube resting on the floor
  void RemoveCube(int index);

  // Whether the last physics step left a contact point (at any distance inside Bullet's contact
  // threshold) between the robot and a wall, fillet, column or divider: the authors' rule.
  bool RobotTouchesObstacle() const;
  // Cubes in play that Bullet has not put to sleep (a cube at rest sleeps; a touch wakes it).
  int CubesAwake() const;

  // The authors' settling: two steps with the drive as it is, then steps with the robot's
  // constraint re-aimed at its current pose with 500 N until no cube and not the robot moved
  // more than 0.5 mm in a step (or `max_steps` were taken). A robot that ends up on a cube (its
  // origin above a quarter of its height) is pulled to a position drawn from `random` in the
  // room. Returns the number of physics steps taken.
  int SettleUntilStill(int max_steps, Random& random);

 private:
  void StepWithDriveAsAimed();  // one physics step; throws StepAbandonedError when asked to stop

  struct Bodies;
  std::unique_ptr<Bodies> bodies_;
  const std::atomic<bool>* abandon_ = nullptr;
};

}  // namespace sam::sim
