// The one seeded generator of an environment instance. Draws are defined here bit for bit
// (not by the standard library's distributions), so a seed gives the same episode everywhere.
#pragma once

#include <cstdint>
#include <random>

namespace sam::sim {

class Random {
 public:
  explicit Random(std::uint64_t seed = 0) : engine_(seed) {}
  void Seed(std::uint64_t seed) { engine_.seed(seed); }

  // Uniform in [low, high).
  double Uniform(double low, double high) {
    const double unit = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    return low + (high - low) * unit;
  }
  // Uniform integer in [0, count).
  int UniformInt(int count) { return static_cast<int>(Uniform(0.0, static_cast<double>(count))); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace sam::sim
