#include "tests/robot_bridge/stations/small_empty_table.h"

#include "robot_bridge/stations/mirror_table.h"
#include "server/sim/config.h"

namespace sam::testing {

sim::ExplicitScene SmallEmptyTable(const sim::Pose2& robot, std::vector<sim::Pose2> cubes,
                                   const std::vector<sim::Obstacle>& extra) {
  const sim::EnvConfig room = sim::PresetConfig("SmallEmpty");
  sim::ExplicitScene table;
  table.room_length_m = room.room_length;
  table.room_width_m = room.room_width;
  table.obstacles = bridge::RoomWallsAndFillets(room);
  table.obstacles.insert(table.obstacles.end(), extra.begin(), extra.end());
  table.robot = robot;
  table.cubes = std::move(cubes);
  return table;
}

}  // namespace sam::testing
