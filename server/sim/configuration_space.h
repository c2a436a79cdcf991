// Configuration space: free = not (occupancy dilated by the robot radius, 6 px) and
// inside the room shrunk by the robot half width; the thin version (occupancy inside the room
// dilated by 2 px) checks straight lines. Updated incrementally as pixels become occupied.
#pragma once

#include <cstdint>
#include <vector>

#include "server/sim/grid.h"

namespace sam::sim {

class ConfigurationSpace {
 public:
  ConfigurationSpace(const MapGeometry& geometry, double room_length_m, double room_width_m);

  void Clear();  // everything inside the shrunk room free again
  // Marks obstacle pixels; returns whether the (normal) configuration space changed.
  bool AddOccupiedPixels(const std::vector<Pixel>& pixels);

  const MapGeometry& geometry() const { return geometry_; }
  const Grid<std::uint8_t>& free() const { return free_; }  // 1 = free
  bool IsFree(Pixel p) const { return free_(p) != 0; }
  bool IsFreeThin(Pixel p) const { return thin_free_(p) != 0; }
  bool InsideRoom(Pixel p) const { return room_mask_(p) != 0; }
  // Changes every time the normal configuration space changes.
  std::uint64_t version() const { return version_; }

  // The free pixel nearest to `p` in Euclidean distance (p itself if free); `p` if none is free.
  Pixel NearestFree(Pixel p) const;

 private:
  MapGeometry geometry_;
  Grid<std::uint8_t> room_mask_;
  Grid<std::uint8_t> free_;
  Grid<std::uint8_t> thin_free_;
  std::vector<Pixel> disk_;       // offsets within the robot radius
  std::vector<Pixel> thin_disk_;  // offsets within the robot half width
  std::uint64_t version_ = 0;
};

// Offsets (dr, dc) with dr^2 + dc^2 <= radius^2 (skimage's disk).
std::vector<Pixel> DiskOffsets(int radius_px);

}  // namespace sam::sim
