#include "robot_bridge/stations/mirror_table.h"

#include <algorithm>
#include <cmath>

#include "server/sim/constants.h"
#include "server/sim/random.h"

namespace sam::bridge {

std::vector<sim::Obstacle> RoomWallsAndFillets(const sim::EnvConfig& config) {
  // Walls and fillets are fixed by the room's size; only columns and dividers use the draws.
  sim::Random unused_draws(0);
  std::vector<sim::Obstacle> obstacles = sim::GenerateObstacles(config, unused_draws);
  // A fillet where a divider meets a wall goes with the divider.
  const auto in_room_corner = [&](const sim::Obstacle& fillet) {
    return std::abs(std::abs(fillet.pose.x_m) - config.room_length / 2) < sim::kRoundedCornerWidth_m &&
           std::abs(std::abs(fillet.pose.y_m) - config.room_width / 2) < sim::kRoundedCornerWidth_m;
  };
  std::erase_if(obstacles, [&](const sim::Obstacle& obstacle) {
    if (obstacle.kind == sim::ObstacleKind::kWall) return false;
    return obstacle.kind != sim::ObstacleKind::kCornerFillet || !in_room_corner(obstacle);
  });
  return obstacles;
}

sim::Pose2 ClampedIntoRoom(const sim::Pose2& pose, double room_length_m, double room_width_m, double margin_m) {
  const double half_x = std::max(0.0, room_length_m / 2 - margin_m);
  const double half_y = std::max(0.0, room_width_m / 2 - margin_m);
  return {std::clamp(pose.x_m, -half_x, half_x), std::clamp(pose.y_m, -half_y, half_y), pose.heading_rad};
}

MirrorTable MirrorTableFromTracking(const sim::EnvConfig& config, const std::vector<sim::Obstacle>& obstacles,
                                    const sim::Pose2& robot, const std::map<int, sim::Pose2>& cubes_by_tag) {
  MirrorTable table;
  table.scene.room_length_m = config.room_length;
  table.scene.room_width_m = config.room_width;
  table.scene.obstacles = obstacles;
  table.scene.robot = ClampedIntoRoom(robot, config.room_length, config.room_width);
  for (const auto& [tag_id, pose] : cubes_by_tag) {
    table.cube_index_by_tag[tag_id] = static_cast<int>(table.scene.cubes.size());
    table.scene.cubes.push_back(ClampedIntoRoom(pose, config.room_length, config.room_width, sim::kCubeWidth_m / 2));
  }
  return table;
}

}  // namespace sam::bridge
