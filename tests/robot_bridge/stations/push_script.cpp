#include "tests/robot_bridge/stations/push_script.h"

#include <cmath>
#include <limits>

#include "server/sim/actions.h"
#include "server/sim/constants.h"

namespace sam::testing {

namespace {

constexpr double kBehindCube_m = 0.1;      // the robot's origin this far behind the cube
constexpr double kInPlace_m = 0.03;        // behind enough to push
constexpr double kWallClearance_m = 0.07;  // where the robot fits

sim::Vec2 Along(sim::Vec2 from, sim::Vec2 to, double distance_m) {
  const double length = sim::Distance(from, to);
  return {from.x_m + (to.x_m - from.x_m) / length * distance_m, from.y_m + (to.y_m - from.y_m) / length * distance_m};
}

}  // namespace

int ActionTowards(const sim::EnvConfig& config, const sim::Pose2& robot, sim::Vec2 target) {
  int best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int action = 0; action < sim::NumActions(config); ++action) {
    const double distance = sim::Distance(sim::DecodeBladeTarget(config, action, robot), target);
    if (distance < best_distance) {
      best_distance = distance;
      best = action;
    }
  }
  return best;
}

int NextPushAction(const sim::EnvConfig& config, const sim::SceneSnapshot& scene) {
  const sim::Vec2 receptacle = scene.receptacle_center_m;
  const double half_x = scene.room_length_m / 2 - kWallClearance_m, half_y = scene.room_width_m / 2 - kWallClearance_m;
  const sim::CubeState* chosen = nullptr;
  sim::Vec2 behind;
  double nearest = std::numeric_limits<double>::infinity();
  for (const sim::CubeState& cube : scene.cubes) {
    if (cube.removed) continue;
    const sim::Vec2 position = cube.pose.position();
    const sim::Vec2 spot = Along(position, receptacle, -kBehindCube_m);
    const bool reachable = std::abs(spot.x_m) <= half_x && std::abs(spot.y_m) <= half_y;
    const double distance = sim::Distance(position, receptacle);
    if (reachable && distance < nearest) {
      nearest = distance;
      chosen = &cube;
      behind = spot;
    }
  }
  if (chosen == nullptr) return -1;
  const sim::Pose2& robot = scene.robot;
  // Close behind the cube: push (the drive turns in place towards the receptacle first).
  const bool in_place = sim::Distance(robot.position(), behind) < kInPlace_m;
  // The planner stops the robot's origin a robot radius short of the blade target.
  if (!in_place) {
    return ActionTowards(config, robot,
                         Along(robot.position(), behind,
                               sim::Distance(robot.position(), behind) + sim::kRobotRadius_m));
  }
  return ActionTowards(config, robot, receptacle);
}

}  // namespace sam::testing
