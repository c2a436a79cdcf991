// A dense row-major 2-D array, and the pixel <-> position convention of the global maps
// (96 pixels per metre: pixel (i, j) <-> x = (j - cols/2)/96, y = (rows/2 - i)/96).
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "server/sim/constants.h"
#include "server/sim/geometry.h"

namespace sam::sim {

struct Pixel {
  int row = 0;
  int col = 0;
  bool operator==(const Pixel&) const = default;
};

template <typename T>
class Grid {
 public:
  Grid() = default;
  Grid(int rows, int cols, T value = T{})
      : rows_(rows), cols_(cols), cells_(static_cast<std::size_t>(rows) * cols, value) {}

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  std::size_t size() const { return cells_.size(); }
  bool Contains(int row, int col) const { return row >= 0 && col >= 0 && row < rows_ && col < cols_; }
  bool Contains(Pixel p) const { return Contains(p.row, p.col); }

  T& operator()(int row, int col) {
    assert(Contains(row, col));
    return cells_[static_cast<std::size_t>(row) * cols_ + col];
  }
  const T& operator()(int row, int col) const {
    assert(Contains(row, col));
    return cells_[static_cast<std::size_t>(row) * cols_ + col];
  }
  T& operator()(Pixel p) { return (*this)(p.row, p.col); }
  const T& operator()(Pixel p) const { return (*this)(p.row, p.col); }
  T& operator[](std::size_t index) { return cells_[index]; }
  const T& operator[](std::size_t index) const { return cells_[index]; }

  void Fill(T value) { std::fill(cells_.begin(), cells_.end(), value); }
  T* data() { return cells_.data(); }
  const T* data() const { return cells_.data(); }
  bool operator==(const Grid&) const = default;

 private:
  int rows_ = 0;
  int cols_ = 0;
  std::vector<T> cells_;
};

// Size and pixel convention of the room-aligned global maps.
class MapGeometry {
 public:
  MapGeometry() = default;
  // The room plus a margin of 96*sqrt(2) px, rounded up to even sizes.
  MapGeometry(double room_length_m, double room_width_m)
      : rows_(RoundUpToEven(room_width_m * kPixelsPerMeter + kLocalMapSize_px * std::sqrt(2.0))),
        cols_(RoundUpToEven(room_length_m * kPixelsPerMeter + kLocalMapSize_px * std::sqrt(2.0))) {}

  int rows() const { return rows_; }
  int cols() const { return cols_; }

  // The pixel containing `position`, clamped to the map.
  Pixel PositionToPixel(Vec2 position) const {
    return {ClampedFloor(rows_ / 2.0 - position.y_m * kPixelsPerMeter, rows_ - 1),
            ClampedFloor(cols_ / 2.0 + position.x_m * kPixelsPerMeter, cols_ - 1)};
  }
  // The pixel's corner position (the convention of the authors' code).
  Vec2 PixelToPosition(Pixel pixel) const {
    return {(pixel.col - cols_ / 2.0) / kPixelsPerMeter, (rows_ / 2.0 - pixel.row) / kPixelsPerMeter};
  }
  Vec2 PixelCenter(Pixel pixel) const {
    return {(pixel.col + 0.5 - cols_ / 2.0) / kPixelsPerMeter, (rows_ / 2.0 - pixel.row - 0.5) / kPixelsPerMeter};
  }

  static int RoundUpToEven(double value) { return static_cast<int>(2.0 * std::ceil(value / 2.0)); }
  // clamp(floor(value), 0, last) for finite values, 0 for NaN. Clamped before it is truncated,
  // where truncation is floor: the camera maps 40,000 points a view through it, and the floor of
  // baseline x86-64 (no roundsd) is a five-instruction sequence.
  static int ClampedFloor(double value, int last) {
    return static_cast<int>(std::min(static_cast<double>(last), std::max(0.0, value)));
  }

 private:
  int rows_ = 0;
  int cols_ = 0;
};

}  // namespace sam::sim
