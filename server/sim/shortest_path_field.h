// Shortest-path distances from one source pixel over the free pixels of a grid, 8-connected
// with step costs 1 and sqrt(2) pixels, with parents to recover paths. Exact Dijkstra with a
// bucket queue of width 1 (no edge is shorter than 1, so a bucket is final once reached).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "server/sim/grid.h"

namespace sam::sim {

class ShortestPathField {
 public:
  static constexpr float kUnreachable = std::numeric_limits<float>::infinity();

  // `source` must be free (snap it first); if it is not, every pixel is unreachable.
  void Compute(const Grid<std::uint8_t>& free, Pixel source);

  bool valid() const { return distance_px_.size() > 0; }
  Pixel source() const { return source_; }
  float DistancePx(Pixel p) const { return distance_px_(p); }
  bool Reachable(Pixel p) const { return distance_px_(p) != kUnreachable; }
  const Grid<float>& distances_px() const { return distance_px_; }

  // Pixels from `target` back to the source, both included; just {target} if unreachable.
  std::vector<Pixel> PathFromTarget(Pixel target) const;

 private:
  Grid<float> distance_px_;
  Grid<std::int8_t> parent_direction_;  // index into the 8 directions, -1 = none
  std::vector<std::vector<std::uint32_t>> buckets_;
  Pixel source_;
};

}  // namespace sam::sim
