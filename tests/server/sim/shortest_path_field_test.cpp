#include "server/sim/shortest_path_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

namespace sam::sim {
namespace {

// Textbook Dijkstra with a binary heap, 8-connected, costs 1 and sqrt(2).
Grid<double> PlainDijkstra(const Grid<std::uint8_t>& free, Pixel source) {
  Grid<double> distance(free.rows(), free.cols(), std::numeric_limits<double>::infinity());
  if (!free(source)) return distance;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  distance(source) = 0;
  queue.push({0.0, source.row * free.cols() + source.col});
  while (!queue.empty()) {
    const auto [d, index] = queue.top();
    queue.pop();
    const int row = index / free.cols(), col = index % free.cols();
    if (d > distance(row, col)) continue;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        if (dr == 0 && dc == 0) continue;
        const int r = row + dr, c = col + dc;
        if (!free.Contains(r, c) || !free(r, c)) continue;
        const double nd = d + ((dr != 0 && dc != 0) ? std::sqrt(2.0) : 1.0);
        if (nd < distance(r, c)) {
          distance(r, c) = nd;
          queue.push({nd, r * free.cols() + c});
        }
      }
    }
  }
  return distance;
}

TEST(ShortestPathField, MatchesPlainDijkstraOnRandomGrids) {
  std::mt19937 random(3);
  for (int trial = 0; trial < 30; ++trial) {
    const int rows = 20 + trial * 3, cols = 30 + trial * 2;
    const double obstacle_density = 0.1 + 0.02 * (trial % 15);
    Grid<std::uint8_t> free(rows, cols, 1);
    std::bernoulli_distribution blocked(obstacle_density);
    for (std::size_t k = 0; k < free.size(); ++k) free[k] = blocked(random) ? 0 : 1;
    // A wall cutting off the right part guarantees unreachable free cells.
    for (int r = 0; r < rows; ++r) free(r, cols - 5) = 0;
    Pixel source{rows / 2, cols / 3};
    free(source) = 1;

    ShortestPathField field;
    field.Compute(free, source);
    const Grid<double> expected = PlainDijkstra(free, source);
    int unreachable_free = 0;
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        SCOPED_TRACE("trial " + std::to_string(trial) + " cell " + std::to_string(r) + "," + std::to_string(c));
        if (std::isinf(expected(r, c))) {
          EXPECT_FALSE(field.Reachable({r, c}));
          unreachable_free += free(r, c);
        } else {
          ASSERT_TRUE(field.Reachable({r, c}));
          EXPECT_NEAR(field.DistancePx({r, c}), expected(r, c), 1e-3);
        }
      }
    }
    EXPECT_GT(unreachable_free, 0);

    // Paths follow free 8-neighbours back to the source and add up to the distance.
    const Pixel target{rows / 2 + 3, cols / 3 + 7};
    if (field.Reachable(target)) {
      const std::vector<Pixel> path = field.PathFromTarget(target);
      ASSERT_EQ(path.front(), target);
      ASSERT_EQ(path.back(), source);
      double length = 0;
      for (std::size_t k = 1; k < path.size(); ++k) {
        const int dr = std::abs(path[k].row - path[k - 1].row), dc = std::abs(path[k].col - path[k - 1].col);
        ASSERT_LE(std::max(dr, dc), 1);
        ASSERT_TRUE(free(path[k]));
        length += (dr && dc) ? std::sqrt(2.0) : 1.0;
      }
      EXPECT_NEAR(length, field.DistancePx(target), 1e-3);
    }
  }
}

TEST(ShortestPathField, BlockedSourceReachesNothing) {
  Grid<std::uint8_t> free(10, 10, 1);
  free(5, 5) = 0;
  ShortestPathField field;
  field.Compute(free, {5, 5});
  EXPECT_FALSE(field.Reachable({5, 6}));
  EXPECT_EQ(field.PathFromTarget({1, 1}).size(), 1u);
}

}  // namespace
}  // namespace sam::sim
