// Grid lines and polyline simplification used to turn a dense grid path into waypoints.
#pragma once

#include <cstdint>
#include <vector>

#include "server/sim/grid.h"

namespace sam::sim {

// The pixels of the Bresenham line from a to b, both included.
std::vector<Pixel> GridLine(Pixel a, Pixel b);

// Douglas-Peucker: keeps the end points and every point farther than `tolerance_px` from the
// line through the kept neighbours.
std::vector<Pixel> SimplifyPolyline(const std::vector<Pixel>& points, double tolerance_px);

// Whether every pixel on the grid line from a to b is nonzero in `free`.
bool LineIsFree(const Grid<std::uint8_t>& free, Pixel a, Pixel b);

}  // namespace sam::sim
