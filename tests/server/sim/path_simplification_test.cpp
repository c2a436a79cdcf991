#include "server/sim/path_simplification.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sam::sim {
namespace {

TEST(PathSimplification, LinesAreConnectedAndPolylinesKeepCorners) {
  const std::vector<Pixel> line = GridLine({2, 3}, {9, -4});
  ASSERT_EQ(line.front(), (Pixel{2, 3}));
  ASSERT_EQ(line.back(), (Pixel{9, -4}));
  for (std::size_t k = 1; k < line.size(); ++k) {
    EXPECT_LE(std::max(std::abs(line[k].row - line[k - 1].row), std::abs(line[k].col - line[k - 1].col)), 1);
  }
  std::vector<Pixel> l_shape;
  for (int c = 0; c <= 10; ++c) l_shape.push_back({0, c});
  for (int r = 1; r <= 10; ++r) l_shape.push_back({r, 10});
  const std::vector<Pixel> simplified = SimplifyPolyline(l_shape, 1.0);
  EXPECT_EQ(simplified, (std::vector<Pixel>{{0, 0}, {0, 10}, {10, 10}}));
}

}  // namespace
}  // namespace sam::sim
