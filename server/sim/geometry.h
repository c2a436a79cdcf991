// Planar poses and the heading arithmetic shared by every part of the simulation.
#pragma once

#include <cmath>
#include <numbers>

namespace sam::sim {

struct Vec2 {
  double x_m = 0.0;
  double y_m = 0.0;
  bool operator==(const Vec2&) const = default;
};

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;  // 0 = facing +x, counter-clockwise positive
  Vec2 position() const { return {x_m, y_m}; }
  bool operator==(const Pose2&) const = default;
};

inline double Distance(Vec2 a, Vec2 b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

// Wraps an angle into [-pi, pi).
inline double WrapHeading(double heading_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double wrapped = std::fmod(heading_rad + std::numbers::pi, kTwoPi);
  if (wrapped < 0) wrapped += kTwoPi;
  return wrapped - std::numbers::pi;
}

// Signed turn from `from_rad` to `to_rad`, in [-pi, pi).
inline double HeadingDifference(double from_rad, double to_rad) { return WrapHeading(to_rad - from_rad); }

inline double DegreesToRadians(double degrees) { return degrees * std::numbers::pi / 180.0; }

}  // namespace sam::sim
