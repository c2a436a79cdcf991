#include "server/sim/configuration_space.h"

#include <cmath>
#include <limits>

#include "server/sim/constants.h"

namespace sam::sim {

std::vector<Pixel> DiskOffsets(int radius_px) {
  std::vector<Pixel> offsets;
  for (int dr = -radius_px; dr <= radius_px; ++dr) {
    for (int dc = -radius_px; dc <= radius_px; ++dc) {
      if (dr * dr + dc * dc <= radius_px * radius_px) offsets.push_back({dr, dc});
    }
  }
  return offsets;
}

ConfigurationSpace::ConfigurationSpace(const MapGeometry& geometry, double room_length_m, double room_width_m)
    : geometry_(geometry),
      room_mask_(geometry.rows(), geometry.cols(), 0),
      disk_(DiskOffsets(kConfigurationSpaceRadius_px)),
      thin_disk_(DiskOffsets(kThinConfigurationSpaceRadius_px)) {
  const int room_rows = MapGeometry::RoundUpToEven((room_width_m - 2 * kRobotHalfWidth_m) * kPixelsPerMeter);
  const int room_cols = MapGeometry::RoundUpToEven((room_length_m - 2 * kRobotHalfWidth_m) * kPixelsPerMeter);
  const int start_row = geometry.rows() / 2 - room_rows / 2;
  const int start_col = geometry.cols() / 2 - room_cols / 2;
  for (int r = start_row; r < start_row + room_rows; ++r) {
    for (int c = start_col; c < start_col + room_cols; ++c) {
      if (room_mask_.Contains(r, c)) room_mask_(r, c) = 1;
    }
  }
  Clear();
}

void ConfigurationSpace::Clear() {
  free_ = room_mask_;
  thin_free_ = Grid<std::uint8_t>(geometry_.rows(), geometry_.cols(), 1);
  ++version_;
}

bool ConfigurationSpace::AddOccupiedPixels(const std::vector<Pixel>& pixels) {
  bool changed = false;
  for (const Pixel& p : pixels) {
    for (const Pixel& d : disk_) {
      const Pixel q{p.row + d.row, p.col + d.col};
      if (free_.Contains(q) && free_(q)) {
        free_(q) = 0;
        changed = true;
      }
    }
    if (!room_mask_(p)) continue;  // the thin space ignores obstacle points outside the room
    for (const Pixel& d : thin_disk_) {
      const Pixel q{p.row + d.row, p.col + d.col};
      if (thin_free_.Contains(q)) thin_free_(q) = 0;
    }
  }
  if (changed) ++version_;
  return changed;
}

Pixel ConfigurationSpace::NearestFree(Pixel p) const {
  if (IsFree(p)) return p;
  const int max_radius = std::max(geometry_.rows(), geometry_.cols());
  Pixel best = p;
  int best_sq = std::numeric_limits<int>::max();
  // Search square rings outwards; a ring at Chebyshev radius r holds no pixel closer than r.
  for (int r = 1; r <= max_radius; ++r) {
    if (r * r > best_sq) break;
    for (int dr = -r; dr <= r; ++dr) {
      const bool edge_row = (dr == -r || dr == r);
      for (int dc = -r; dc <= r; dc += edge_row ? 1 : 2 * r) {
        const Pixel q{p.row + dr, p.col + dc};
        const int distance_sq = dr * dr + dc * dc;
        if (distance_sq < best_sq && free_.Contains(q) && free_(q)) {
          best = q;
          best_sq = distance_sq;
        }
      }
    }
  }
  return best;
}

}  // namespace sam::sim
