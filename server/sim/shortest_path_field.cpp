#include "server/sim/shortest_path_field.h"

#include <cmath>

namespace sam::sim {
namespace {

constexpr int kDirections[8][2] = {{-1, -1}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}};
const float kStepCost[8] = {std::sqrt(2.0f), 1.0f, std::sqrt(2.0f), 1.0f, std::sqrt(2.0f), 1.0f, std::sqrt(2.0f), 1.0f};

}  // namespace

void ShortestPathField::Compute(const Grid<std::uint8_t>& free, Pixel source) {
  const int rows = free.rows(), cols = free.cols();
  if (distance_px_.rows() != rows || distance_px_.cols() != cols) {
    distance_px_ = Grid<float>(rows, cols, kUnreachable);
    parent_direction_ = Grid<std::int8_t>(rows, cols, -1);
  } else {
    distance_px_.Fill(kUnreachable);
    parent_direction_.Fill(-1);
  }
  source_ = source;
  if (!free.Contains(source) || !free(source)) return;

  for (auto& bucket : buckets_) bucket.clear();
  auto push = [&](std::uint32_t index, float distance) {
    const auto bucket = static_cast<std::size_t>(distance);
    if (bucket >= buckets_.size()) buckets_.resize(bucket + 1);
    buckets_[bucket].push_back(index);
  };
  const std::uint8_t* is_free = free.data();
  float* distance = distance_px_.data();
  std::int8_t* parent = parent_direction_.data();

  const auto source_index = static_cast<std::uint32_t>(source.row * cols + source.col);
  distance[source_index] = 0.0f;
  push(source_index, 0.0f);
  for (std::size_t b = 0; b < buckets_.size(); ++b) {
    // Entries pushed to this bucket while processing it cannot exist (every step costs >= 1).
    for (std::size_t k = 0; k < buckets_[b].size(); ++k) {
      const std::uint32_t u = buckets_[b][k];
      const float du = distance[u];
      if (static_cast<std::size_t>(du) != b) continue;  // stale entry: improved into an earlier bucket
      const int row = static_cast<int>(u) / cols, col = static_cast<int>(u) % cols;
      for (int d = 0; d < 8; ++d) {
        const int r = row + kDirections[d][0], c = col + kDirections[d][1];
        if (r < 0 || c < 0 || r >= rows || c >= cols) continue;
        const auto v = static_cast<std::uint32_t>(r * cols + c);
        if (!is_free[v]) continue;
        const float dv = du + kStepCost[d];
        if (dv < distance[v]) {
          distance[v] = dv;
          parent[v] = static_cast<std::int8_t>((d + 4) % 8);  // the direction back towards u
          push(v, dv);
        }
      }
    }
  }
}

std::vector<Pixel> ShortestPathField::PathFromTarget(Pixel target) const {
  std::vector<Pixel> path = {target};
  if (!distance_px_.Contains(target) || !Reachable(target)) return path;
  Pixel p = target;
  while (!(p == source_)) {
    const int d = parent_direction_(p);
    if (d < 0) break;
    p = Pixel{p.row + kDirections[d][0], p.col + kDirections[d][1]};
    path.push_back(p);
  }
  return path;
}

}  // namespace sam::sim
