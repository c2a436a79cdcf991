#include "server/sim/layout.h"

#include <gtest/gtest.h>

#include <cmath>

#include "server/sim/constants.h"

namespace sam::sim {
namespace {

std::vector<Obstacle> OfKind(const RoomLayout& layout, ObstacleKind kind) {
  std::vector<Obstacle> result;
  for (const auto& obstacle : layout.obstacles) {
    if (obstacle.kind == kind) result.push_back(obstacle);
  }
  return result;
}

Vec2 Half(const Obstacle& box) { return {box.length_m / 2, box.width_m / 2}; }

class LayoutOverSeeds : public ::testing::TestWithParam<std::string> {};

TEST_P(LayoutOverSeeds, ObeysEverySpecConstraint) {
  const EnvConfig config = PresetConfig(GetParam());
  const double L = config.room_length, W = config.room_width;
  const Vec2 receptacle = ReceptacleCenter(L, W);
  EXPECT_NEAR(receptacle.x_m, L / 2 - 0.075, 1e-12);
  EXPECT_NEAR(receptacle.y_m, W / 2 - 0.075, 1e-12);
  const Vec2 receptacle_half{kReceptacleWidth_m / 2, kReceptacleWidth_m / 2};
  int column_count_seen[9] = {};
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    Random random(seed);
    const RoomLayout layout = GenerateRoomLayout(config, random);
    SCOPED_TRACE("seed " + std::to_string(seed));
    ASSERT_EQ(OfKind(layout, ObstacleKind::kWall).size(), 4u);

    const auto columns = OfKind(layout, ObstacleKind::kColumn);
    const auto dividers = OfKind(layout, ObstacleKind::kDivider);
    const auto fillets = OfKind(layout, ObstacleKind::kCornerFillet);
    switch (config.obstacle_config) {
      case ObstacleConfig::kSmallEmpty:
        EXPECT_TRUE(columns.empty());
        EXPECT_TRUE(dividers.empty());
        break;
      case ObstacleConfig::kSmallColumns:
        EXPECT_GE(columns.size(), 1u);
        EXPECT_LE(columns.size(), 3u);
        break;
      case ObstacleConfig::kLargeColumns:
        EXPECT_GE(columns.size(), 1u);
        EXPECT_LE(columns.size(), 8u);
        break;
      case ObstacleConfig::kLargeDivider: ASSERT_EQ(dividers.size(), 1u); break;
    }
    if (columns.size() < 9) ++column_count_seen[columns.size()];
    for (std::size_t a = 0; a < columns.size(); ++a) {
      const Obstacle& column = columns[a];
      EXPECT_DOUBLE_EQ(column.length_m, 0.10);
      EXPECT_DOUBLE_EQ(column.width_m, 0.10);
      const double margin = 2 * 0.08 + 0.05;
      EXPECT_GE(column.pose.x_m, -L / 2 + margin);
      EXPECT_LE(column.pose.x_m, L / 2 - margin);
      EXPECT_GE(column.pose.y_m, -W / 2 + margin);
      EXPECT_LE(column.pose.y_m, W / 2 - margin);
      // Grown by 0.08, it touches neither the receptacle nor another grown column.
      EXPECT_GT(AxisAlignedBoxDistance(column.pose.position(), Half(column), receptacle, receptacle_half), 0.08);
      for (std::size_t b = a + 1; b < columns.size(); ++b) {
        EXPECT_GT(AxisAlignedBoxDistance(column.pose.position(), Half(column), columns[b].pose.position(),
                                         Half(columns[b])),
                  0.16);
      }
    }
    for (const Obstacle& divider : dividers) {
      EXPECT_DOUBLE_EQ(divider.length_m, 0.80);
      EXPECT_DOUBLE_EQ(divider.width_m, 0.05);
      EXPECT_NEAR(divider.pose.x_m + divider.length_m / 2, L / 2, 1e-12) << "joined to the right wall";
      const double margin = (2 + std::sqrt(2.0)) * 0.1006834873 + 0.025;
      EXPECT_GE(divider.pose.y_m, -W / 2 + margin);
      EXPECT_LE(divider.pose.y_m, W / 2 - margin);
      EXPECT_GT(AxisAlignedBoxDistance(divider.pose.position(), Half(divider), receptacle, receptacle_half), 0.0);
    }
    EXPECT_EQ(fillets.size(), dividers.empty() ? 3u : 5u);
    for (const Obstacle& fillet : fillets) {
      // The fillet's square corner sits in a room corner (or where the divider meets the wall),
      // never in the receptacle's corner.
      const double c = std::cos(fillet.pose.heading_rad), s = std::sin(fillet.pose.heading_rad);
      const double h = kRoundedCornerWidth_m / 2;
      const Vec2 corner{fillet.pose.x_m + c * -h - s * h, fillet.pose.y_m + s * -h + c * h};
      EXPECT_TRUE(std::abs(std::abs(corner.x_m) - L / 2) < 1e-9);
      EXPECT_FALSE(corner.x_m > 0 && std::abs(corner.y_m - W / 2) < 1e-9) << "no fillet in the receptacle corner";
    }

    ASSERT_EQ(static_cast<int>(layout.cube_starts.size()), config.num_cubes);
    for (const Pose2& cube : layout.cube_starts) {
      EXPECT_FALSE(CubeInReceptacle(cube.position(), L, W));
      EXPECT_LE(std::abs(cube.x_m), L / 2 - kCubeWidth_m / 2);
      EXPECT_LE(std::abs(cube.y_m), W / 2 - kCubeWidth_m / 2);
      EXPECT_GE(cube.heading_rad, -std::numbers::pi);
      EXPECT_LT(cube.heading_rad, std::numbers::pi);
    }
    EXPECT_LE(std::abs(layout.robot_start.x_m), L / 2 - kRobotRadius_m);
    EXPECT_LE(std::abs(layout.robot_start.y_m), W / 2 - kRobotRadius_m);
  }
  if (config.obstacle_config == ObstacleConfig::kLargeColumns) {
    EXPECT_GT(column_count_seen[1], 0);
    EXPECT_GT(column_count_seen[8] + column_count_seen[7], 0) << "many columns also occur";
  }
}

INSTANTIATE_TEST_SUITE_P(AllEnvironments, LayoutOverSeeds,
                         ::testing::Values("SmallEmpty", "SmallColumns", "LargeColumns", "LargeDivider"));

// Columns and the divider, the obstacles inside the room.
std::vector<Obstacle> Interior(const RoomLayout& layout) {
  std::vector<Obstacle> result = OfKind(layout, ObstacleKind::kColumn);
  for (const Obstacle& divider : OfKind(layout, ObstacleKind::kDivider)) result.push_back(divider);
  return result;
}

struct Overlaps {
  int robots = 0;  // robot starts closer than its radius to a column or the divider
  int cubes = 0;   // cube centres inside a column or the divider
};

Overlaps CountOverlaps(const std::string& env, bool spawn_clear, int seeds) {
  EnvConfig config = PresetConfig(env);
  config.spawn_clear_of_obstacles = spawn_clear;
  Overlaps overlaps;
  for (int seed = 0; seed < seeds; ++seed) {
    Random random(seed);
    const RoomLayout layout = GenerateRoomLayout(config, random);
    for (const Obstacle& box : Interior(layout)) {
      const double robot_m =
          AxisAlignedBoxDistance(layout.robot_start.position(), {0, 0}, box.pose.position(), Half(box));
      if (robot_m <= kRobotRadius_m) ++overlaps.robots;
      for (const Pose2& cube : layout.cube_starts) {
        if (AxisAlignedBoxDistance(cube.position(), {0, 0}, box.pose.position(), Half(box)) == 0) ++overlaps.cubes;
      }
    }
  }
  return overlaps;
}

// The authors draw the robot clear of the walls only, and cubes anywhere outside the receptacle:
// in their SmallColumns a robot drawn into a column can stay wedged there for a whole episode,
// and the non-movement rate depends on it (docs/SIMULATION.md). That is the default here too.
TEST(Layout, StartsMayOverlapColumnsAndTheDividerAsTheAuthorsUnlessAskedToBeClear) {
  for (const std::string env : {"SmallColumns", "LargeColumns", "LargeDivider"}) {
    SCOPED_TRACE(env);
    const Overlaps authors = CountOverlaps(env, /*spawn_clear=*/false, 200);
    EXPECT_GT(authors.robots, 0);
    EXPECT_GT(authors.cubes, 0);
    const Overlaps clear = CountOverlaps(env, /*spawn_clear=*/true, 200);
    EXPECT_EQ(clear.robots, 0);
    EXPECT_EQ(clear.cubes, 0);
  }
}

TEST(Layout, SameSeedSameLayoutAndDifferentSeedsDiffer) {
  const EnvConfig config = PresetConfig("LargeColumns");
  Random a(7), b(7), c(8);
  const RoomLayout first = GenerateRoomLayout(config, a), second = GenerateRoomLayout(config, b),
                   other = GenerateRoomLayout(config, c);
  ASSERT_EQ(first.cube_starts.size(), second.cube_starts.size());
  for (std::size_t k = 0; k < first.cube_starts.size(); ++k) EXPECT_EQ(first.cube_starts[k], second.cube_starts[k]);
  EXPECT_EQ(first.robot_start, second.robot_start);
  EXPECT_NE(first.robot_start, other.robot_start);
}

TEST(Layout, ReceptacleTestPullsSqueezedCubesBackInside) {
  const double L = 1.0, W = 0.5;
  EXPECT_TRUE(CubeInReceptacle({0.425, 0.175}, L, W));
  EXPECT_FALSE(CubeInReceptacle({0.3, 0.175}, L, W));
  // A cube pressed into the wall beyond the room edge counts as at the wall's inner side.
  EXPECT_TRUE(CubeInReceptacle({0.49, 0.24}, L, W));
  const double edge = 0.425 - (0.15 - 0.044) / 2;
  EXPECT_FALSE(CubeInReceptacle({edge - 1e-6, 0.175}, L, W));
  EXPECT_TRUE(CubeInReceptacle({edge + 1e-6, 0.175}, L, W));
}

}  // namespace
}  // namespace sam::sim
