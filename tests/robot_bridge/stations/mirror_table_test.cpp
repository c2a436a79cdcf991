#include "robot_bridge/stations/mirror_table.h"

#include <gtest/gtest.h>

#include "server/sim/environment.h"

namespace sam::bridge {
namespace {

int Count(const std::vector<sim::Obstacle>& obstacles, sim::ObstacleKind kind) {
  int count = 0;
  for (const sim::Obstacle& obstacle : obstacles) count += obstacle.kind == kind ? 1 : 0;
  return count;
}

TEST(MirrorTable, EveryRoomIsItsFourWallsAndThreeCornerFillets) {
  for (const char* room : {"SmallEmpty", "SmallColumns", "LargeColumns", "LargeDivider"}) {
    const std::vector<sim::Obstacle> obstacles = RoomWallsAndFillets(sim::PresetConfig(room));
    EXPECT_EQ(obstacles.size(), 7u) << room;
    EXPECT_EQ(Count(obstacles, sim::ObstacleKind::kWall), 4) << room;
    EXPECT_EQ(Count(obstacles, sim::ObstacleKind::kCornerFillet), 3) << room;
  }
}

TEST(MirrorTable, PosesAreKeptInsideTheRoom) {
  const sim::Pose2 clamped = ClampedIntoRoom({0.52, -0.3, 1.0}, 1.0, 0.5, 0.02);
  EXPECT_DOUBLE_EQ(clamped.x_m, 0.48);
  EXPECT_DOUBLE_EQ(clamped.y_m, -0.23);
  EXPECT_DOUBLE_EQ(clamped.heading_rad, 1.0);
  const sim::Pose2 inside = ClampedIntoRoom({0.1, 0.2, -2.0}, 1.0, 0.5);
  EXPECT_DOUBLE_EQ(inside.x_m, 0.1);
  EXPECT_DOUBLE_EQ(inside.y_m, 0.2);
}

TEST(MirrorTable, CubesAreIndexedInTagOrderAndTheSceneLoadsIntoTheRoom) {
  const sim::EnvConfig config = sim::PresetConfig("SmallEmpty");
  const MirrorTable table = MirrorTableFromTracking(config, RoomWallsAndFillets(config), {0.501, 0.0, 0.0},
                                                    {{21, {0.1, 0.1, 0.0}}, {7, {-0.2, 0.1, 0.3}}});
  ASSERT_EQ(table.scene.cubes.size(), 2u);
  EXPECT_EQ(table.cube_index_by_tag.at(7), 0);
  EXPECT_EQ(table.cube_index_by_tag.at(21), 1);
  EXPECT_DOUBLE_EQ(table.scene.cubes[0].x_m, -0.2);
  EXPECT_DOUBLE_EQ(table.scene.robot.x_m, 0.5);  // a millimetre outside, put back in
  sim::Environment mirror(config);
  mirror.ResetToScene(table.scene);
  EXPECT_EQ(mirror.num_cubes(), 2);
}

}  // namespace
}  // namespace sam::bridge
