#include "server/sim/local_crop.h"

#include <cmath>

#include "server/sim/actions.h"
#include "server/sim/constants.h"

namespace sam::sim {

void LocalCrop::SetPose(const MapGeometry& geometry, const Pose2& robot) {
  global_indices_.resize(static_cast<std::size_t>(kLocalMapSize_px) * kLocalMapSize_px);
  // Robot frame: forward f = (cos h, sin h), right r = (sin h, -cos h).
  const double c = std::cos(robot.heading_rad), s = std::sin(robot.heading_rad);
  for (int i = 0; i < kLocalMapSize_px; ++i) {
    for (int j = 0; j < kLocalMapSize_px; ++j) {
      const Vec2 offset = PixelToRobotFrameOffset(i, j);
      const double x = robot.x_m + offset.x_m * s + offset.y_m * c;
      const double y = robot.y_m - offset.x_m * c + offset.y_m * s;
      const int row = static_cast<int>(std::floor(geometry.rows() / 2.0 - y * kPixelsPerMeter));
      const int col = static_cast<int>(std::floor(geometry.cols() / 2.0 + x * kPixelsPerMeter));
      const bool inside = row >= 0 && col >= 0 && row < geometry.rows() && col < geometry.cols();
      global_indices_[static_cast<std::size_t>(i) * kLocalMapSize_px + j] =
          inside ? row * geometry.cols() + col : kOutside;
    }
  }
}

}  // namespace sam::sim
