#include "server/sim/overhead_map.h"

#include <array>
#include <limits>

namespace sam::sim {

namespace {
constexpr float kUnseen = std::numeric_limits<float>::infinity();
}

OverheadMap::OverheadMap(const MapGeometry& geometry)
    : geometry_(geometry),
      overhead_(geometry.rows(), geometry.cols(), 0.0f),
      occupancy_(geometry.rows(), geometry.cols(), 0),
      view_lowest_z_(geometry.rows(), geometry.cols(), kUnseen) {}

void OverheadMap::Clear() {
  overhead_.Fill(0.0f);
  occupancy_.Fill(0);
}

void OverheadMap::Integrate(const CameraImage& image, std::vector<Pixel>& newly_occupied) {
  // The overhead value of each class, as stored: class / kMaxClass.
  static const std::array<float, 256> class_value = [] {
    std::array<float, 256> values{};
    for (int c = 0; c < 256; ++c) values[c] = static_cast<float>(c / kMaxClass);
    return values;
  }();

  touched_.clear();
  const std::size_t cols = static_cast<std::size_t>(geometry_.cols());
  const std::size_t num_points = image.points.size();
  for (std::size_t k = 0; k < num_points; ++k) {
    const ObjectClass object_class = image.classes[k];
    if (object_class == ObjectClass::kNone) continue;
    const Vec3f& point = image.points[k];
    const Pixel pixel = geometry_.PositionToPixel({point.x, point.y});
    const std::size_t index = static_cast<std::size_t>(pixel.row) * cols + pixel.col;
    if (object_class == ObjectClass::kObstacle && occupancy_[index] == 0) {
      occupancy_[index] = 1;
      newly_occupied.push_back(pixel);
    }
    float& lowest_z = view_lowest_z_[index];
    if (lowest_z == kUnseen) touched_.push_back(static_cast<std::uint32_t>(index));
    if (point.z < lowest_z) {
      lowest_z = point.z;
      overhead_[index] = class_value[static_cast<unsigned char>(object_class)];
    }
  }
  for (std::uint32_t index : touched_) view_lowest_z_[index] = kUnseen;
}

}  // namespace sam::sim
