// The global overhead map and occupancy map of one episode, accumulated from camera
// point clouds: each view overwrites the pixels it sees with the class of its lowest point there,
// as the authors' environment does (it writes a view's points sorted by falling height, so the
// lowest point of a pixel is written last): where a wall's or a cube's face meets the floor in one
// pixel, the pixel shows floor.
#pragma once

#include <cstdint>
#include <vector>

#include "server/sim/camera.h"
#include "server/sim/grid.h"

namespace sam::sim {

class OverheadMap {
 public:
  explicit OverheadMap(const MapGeometry& geometry);

  void Clear();
  // Adds a view; appends to `newly_occupied` every pixel that became occupied by it.
  void Integrate(const CameraImage& image, std::vector<Pixel>& newly_occupied);

  const MapGeometry& geometry() const { return geometry_; }
  const Grid<float>& overhead() const { return overhead_; }           // class / 8, 0 = unobserved
  const Grid<std::uint8_t>& occupancy() const { return occupancy_; }  // 1 where an obstacle was seen

 private:
  MapGeometry geometry_;
  Grid<float> overhead_;
  Grid<std::uint8_t> occupancy_;
  Grid<float> view_lowest_z_;  // scratch: lowest point of the current view per pixel
  std::vector<std::uint32_t> touched_;
};

}  // namespace sam::sim
