#include "server/sim/path_simplification.h"

#include <cmath>
#include <cstdlib>

namespace sam::sim {

std::vector<Pixel> GridLine(Pixel a, Pixel b) {
  std::vector<Pixel> pixels;
  int r = a.row, c = a.col;
  const int dr = std::abs(b.row - a.row), dc = std::abs(b.col - a.col);
  const int step_r = b.row >= a.row ? 1 : -1, step_c = b.col >= a.col ? 1 : -1;
  pixels.reserve(static_cast<std::size_t>(std::max(dr, dc)) + 1);
  if (dc >= dr) {
    int error = 2 * dr - dc;
    for (int k = 0; k <= dc; ++k) {
      pixels.push_back({r, c});
      if (error > 0) {
        r += step_r;
        error -= 2 * dc;
      }
      error += 2 * dr;
      c += step_c;
    }
  } else {
    int error = 2 * dc - dr;
    for (int k = 0; k <= dr; ++k) {
      pixels.push_back({r, c});
      if (error > 0) {
        c += step_c;
        error -= 2 * dr;
      }
      error += 2 * dc;
      r += step_r;
    }
  }
  return pixels;
}

bool LineIsFree(const Grid<std::uint8_t>& free, Pixel a, Pixel b) {
  for (const Pixel& p : GridLine(a, b)) {
    if (!free.Contains(p) || !free(p)) return false;
  }
  return true;
}

namespace {

double DistanceToLine(Pixel p, Pixel a, Pixel b) {
  const double dr = b.row - a.row, dc = b.col - a.col;
  const double length = std::hypot(dr, dc);
  if (length == 0) return std::hypot(p.row - a.row, p.col - a.col);
  return std::abs(dr * (a.col - p.col) - dc * (a.row - p.row)) / length;
}

void Simplify(const std::vector<Pixel>& points, std::size_t first, std::size_t last, double tolerance,
              std::vector<bool>& keep) {
  if (last <= first + 1) return;
  double farthest = -1.0;
  std::size_t farthest_index = first;
  for (std::size_t k = first + 1; k < last; ++k) {
    const double distance = DistanceToLine(points[k], points[first], points[last]);
    if (distance > farthest) {
      farthest = distance;
      farthest_index = k;
    }
  }
  if (farthest > tolerance) {
    keep[farthest_index] = true;
    Simplify(points, first, farthest_index, tolerance, keep);
    Simplify(points, farthest_index, last, tolerance, keep);
  }
}

}  // namespace

std::vector<Pixel> SimplifyPolyline(const std::vector<Pixel>& points, double tolerance_px) {
  if (points.size() <= 2) return points;
  std::vector<bool> keep(points.size(), false);
  keep.front() = keep.back() = true;
  Simplify(points, 0, points.size() - 1, tolerance_px, keep);
  std::vector<Pixel> simplified;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (keep[k]) simplified.push_back(points[k]);
  }
  return simplified;
}

}  // namespace sam::sim
