// The robot-centred, robot-aligned 96x96 crop of a global map: crop pixel (i, j) shows
// the map at the robot-frame offset its action would target, nearest-neighbour sampled.
#pragma once

#include <cstdint>
#include <vector>

#include "server/sim/geometry.h"
#include "server/sim/grid.h"

namespace sam::sim {

class LocalCrop {
 public:
  static constexpr std::int32_t kOutside = -1;

  // Computes which global pixel every crop pixel samples for a robot at `robot`.
  void SetPose(const MapGeometry& geometry, const Pose2& robot);

  // Global row-major index sampled by crop pixel k (row-major), or kOutside.
  const std::vector<std::int32_t>& global_indices() const { return global_indices_; }

  // Samples `global` (same geometry) into out[96*96]; `outside` where off the map.
  template <typename T>
  void Sample(const Grid<T>& global, float* out, float outside = 0.0f) const {
    for (std::size_t k = 0; k < global_indices_.size(); ++k) {
      const std::int32_t index = global_indices_[k];
      out[k] = index == kOutside ? outside : static_cast<float>(global[static_cast<std::size_t>(index)]);
    }
  }

 private:
  std::vector<std::int32_t> global_indices_;
};

}  // namespace sam::sim
