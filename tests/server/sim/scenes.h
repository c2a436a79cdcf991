// Hand-built rooms for tests: the SmallEmpty room with chosen cubes, robot and extra obstacles.
#pragma once

#include <vector>

#include "server/sim/config.h"
#include "server/sim/layout.h"
#include "server/sim/random.h"

namespace sam::sim::testing {

inline RoomLayout EmptyRoom(const Pose2& robot, std::vector<Pose2> cubes, std::vector<Obstacle> extra = {}) {
  Random random(0);
  RoomLayout layout;
  const EnvConfig config = PresetConfig("SmallEmpty");
  layout.room_length_m = config.room_length;
  layout.room_width_m = config.room_width;
  layout.receptacle_center_m = ReceptacleCenter(config.room_length, config.room_width);
  layout.obstacles = GenerateObstacles(config, random);
  layout.obstacles.insert(layout.obstacles.end(), extra.begin(), extra.end());
  layout.robot_start = robot;
  layout.cube_starts = std::move(cubes);
  return layout;
}

inline Obstacle Column(double x_m, double y_m) { return Obstacle{ObstacleKind::kColumn, Pose2{x_m, y_m, 0}, 0.1, 0.1}; }

}  // namespace sam::sim::testing
