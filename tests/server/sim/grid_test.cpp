#include "server/sim/grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sam::sim {
namespace {

// The pixel of a position is clamp(floor(...)) however it is computed: at the map's edges, just
// inside and outside them, and far away.
TEST(MapGeometry, PositionToPixelIsTheClampedFloorEverywhere) {
  const MapGeometry geometry(1.0, 0.5);  // 232 x 184 pixels
  auto reference = [&](Vec2 position) {
    const int row = static_cast<int>(std::floor(geometry.rows() / 2.0 - position.y_m * kPixelsPerMeter));
    const int col = static_cast<int>(std::floor(geometry.cols() / 2.0 + position.x_m * kPixelsPerMeter));
    return Pixel{std::clamp(row, 0, geometry.rows() - 1), std::clamp(col, 0, geometry.cols() - 1)};
  };
  const double half_width_m = geometry.cols() / 2.0 / kPixelsPerMeter;
  const double half_height_m = geometry.rows() / 2.0 / kPixelsPerMeter;
  for (double x : {-100.0, -half_width_m - 0.004, -half_width_m - 1e-9, -half_width_m, -half_width_m + 1e-9, -0.3,
                   -1e-12, 0.0, 1e-12, 0.2, half_width_m - 1e-9, half_width_m, half_width_m + 0.004, 100.0}) {
    for (double y : {-50.0, -half_height_m - 1e-9, -half_height_m, -0.1, 0.0, 0.1, half_height_m - 1e-9, half_height_m,
                     half_height_m + 1e-9, 50.0}) {
      EXPECT_EQ(geometry.PositionToPixel({x, y}), reference({x, y})) << x << ", " << y;
    }
  }
  EXPECT_EQ(geometry.PositionToPixel({0.0, 0.0}), (Pixel{92, 116}));
  EXPECT_EQ(geometry.PositionToPixel({-1.0 / kPixelsPerMeter / 2, 0.0}).col, 115) << "just left of the centre line";
}

TEST(MapGeometry, ClampedFloorOfNonFiniteValues) {
  const double infinity = std::numeric_limits<double>::infinity();
  EXPECT_EQ(MapGeometry::ClampedFloor(infinity, 9), 9);
  EXPECT_EQ(MapGeometry::ClampedFloor(-infinity, 9), 0);
  EXPECT_EQ(MapGeometry::ClampedFloor(std::numeric_limits<double>::quiet_NaN(), 9), 0);
  EXPECT_EQ(MapGeometry::ClampedFloor(-0.5, 9), 0);
  EXPECT_EQ(MapGeometry::ClampedFloor(8.999, 9), 8);
  EXPECT_EQ(MapGeometry::ClampedFloor(9.5, 9), 9);
}

}  // namespace
}  // namespace sam::sim
