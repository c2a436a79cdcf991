// The Bullet world of one environment (SPEC §2): floor, static obstacles, cubes, and the robot,
// driven by a force-limited constraint towards a target pose, stepped at 240 Hz.
#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include "server/sim/geometry.h"
#include "server/sim/layout.h"

namespace sam::sim {

struct BodyPose3 {
  Pose2 pose;  // position in the plane and yaw
  double z_m = 0.0;
};

class World {
 public:
  explicit World(const RoomLayout& layout);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // One physics step of 1/240 s, driving the robot towards `target` with at most `max_force_N`.
  // Throws StepAbandonedError (environment.h) instead when the abandon flag is raised.
  void Step(const Pose2& robot_target, double max_force_N);
  void SetAbandonFlag(const std::atomic<bool>* flag) { abandon_ = flag; }

  Pose2 RobotPose() const;
  // Teleports the robot (and its drive target) to `pose`; for resets and the robot bridge.
  void SetRobotPose(const Pose2& pose);

  int num_cubes() const;
  bool CubeRemoved(int index) const;
  BodyPose3 CubePose(int index) const;
  void SetCubePose(int index, const Pose2& pose);  // places the cube resting on the floor
  void RemoveCube(int index);

  // Whether the robot touches a wall, fillet, column or divider.
  bool RobotTouchesObstacle() const;

  // Steps with the robot held where it is until nothing moves more than 0.5 mm per step
  // (or the step limit); returns the number of physics steps taken.
  int SettleUntilStill(int max_steps);

 private:
  struct Bodies;
  std::unique_ptr<Bodies> bodies_;
  const std::atomic<bool>* abandon_ = nullptr;
};

}  // namespace sam::sim
