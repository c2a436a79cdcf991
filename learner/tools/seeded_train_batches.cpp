#include "learner/tools/seeded_train_batches.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "server/sim/state.h"

namespace sam::learner {
namespace {

constexpr int kPatch_px = 6;
constexpr int kObstacleClass = 2;
constexpr double kPixelsPerMeter = 96.0;
constexpr double kDistanceChannelScale = 0.25;
constexpr double kLargeRewardScale = 5.0;

// Uniform in [0, 1) from the top 53 bits: the same numbers wherever std::mt19937_64 is.
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double Uniform(std::mt19937_64& rng, double low, double high) { return low + (high - low) * Uniform01(rng); }
std::int64_t Below(std::mt19937_64& rng, std::int64_t count) {
  return static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(count));
}

void FillState(std::mt19937_64& rng, const ObservationShape& shape, float* state) {
  const std::size_t plane = static_cast<std::size_t>(shape.height) * shape.width;
  float* overhead = state;
  for (int pi = 0; pi < shape.height; pi += kPatch_px) {
    for (int pj = 0; pj < shape.width; pj += kPatch_px) {
      const float value = static_cast<float>(Below(rng, 6)) / 8.0f;
      for (int i = pi; i < std::min(pi + kPatch_px, shape.height); ++i) {
        for (int j = pj; j < std::min(pj + kPatch_px, shape.width); ++j) overhead[i * shape.width + j] = value;
      }
    }
  }
  std::copy(sim::RobotChannel().begin(), sim::RobotChannel().end(), state + plane);
  for (int c = 2; c < shape.channels; ++c) {
    float* channel = state + c * plane;
    const double source_i = Uniform(rng, -0.5 * shape.height, 1.5 * shape.height);
    const double source_j = Uniform(rng, -0.5 * shape.width, 1.5 * shape.width);
    float minimum = INFINITY;
    for (int i = 0; i < shape.height; ++i) {
      for (int j = 0; j < shape.width; ++j) {
        const double distance_m = std::hypot(i - source_i, j - source_j) / kPixelsPerMeter;
        channel[i * shape.width + j] = static_cast<float>(distance_m / std::sqrt(2.0) * kDistanceChannelScale);
        minimum = std::min(minimum, channel[i * shape.width + j]);
      }
    }
    for (std::size_t p = 0; p < plane; ++p) {
      const bool obstacle = overhead[p] == static_cast<float>(kObstacleClass) / 8.0f;
      channel[p] = obstacle ? 0.0f : channel[p] - minimum;
    }
  }
}

}  // namespace

std::vector<TransitionBatch> SeededTrainBatches(const SeededBatchSpec& spec) {
  if (spec.batch_count < 1) {
    throw std::invalid_argument("seeded batches: batch_count " + std::to_string(spec.batch_count) + " (at least 1)");
  }
  if (spec.batch_size < 2) {
    throw std::invalid_argument("seeded batches: batch_size " + std::to_string(spec.batch_size) +
                                " (at least 2: a batch holds a terminal and a nonterminal transition)");
  }
  if (spec.shape.channels < 2) {
    throw std::invalid_argument("seeded batches: " + std::to_string(spec.shape.channels) +
                                " channels (at least 2: overhead map and robot)");
  }
  const std::size_t plane = static_cast<std::size_t>(spec.shape.height) * spec.shape.width;
  if (plane != sim::RobotChannel().size()) {
    throw std::invalid_argument("seeded batches: a " + std::to_string(spec.shape.height) + "x" +
                                std::to_string(spec.shape.width) + " state, but the robot channel has " +
                                std::to_string(sim::RobotChannel().size()) + " pixels");
  }
  if (spec.num_actions < 1) {
    throw std::invalid_argument("seeded batches: num_actions " + std::to_string(spec.num_actions) + " (at least 1)");
  }
  std::mt19937_64 rng(spec.seed);
  std::vector<TransitionBatch> batches(spec.batch_count);
  for (int k = 0; k < spec.batch_count; ++k) {
    TransitionBatch& batch = batches[k];
    const int n = spec.batch_size;
    batch.size = n;
    batch.shape = spec.shape;
    batch.states.assign(n * spec.shape.floats(), 0.0f);
    batch.next_states.assign(n * spec.shape.floats(), 0.0f);
    batch.actions.resize(n);
    batch.rewards.resize(n);
    batch.ministeps.resize(n);
    batch.nonterminal.resize(n);
    for (int t = 0; t < n; ++t) {
      bool terminal = Uniform01(rng) < 0.15;
      if (t == k % n) terminal = true;
      if (t == (k + 1) % n) terminal = false;
      FillState(rng, spec.shape, batch.states.data() + t * spec.shape.floats());
      if (!terminal) FillState(rng, spec.shape, batch.next_states.data() + t * spec.shape.floats());
      batch.nonterminal[t] = terminal ? 0.0f : 1.0f;
      batch.actions[t] = Below(rng, spec.num_actions);
      double reward = Uniform(rng, -0.5, 0.5);
      if (Uniform01(rng) < 0.1) reward += 1.0;
      if (Uniform01(rng) < 0.1) reward -= 0.25;
      if (k % 3 == 2) reward *= kLargeRewardScale;
      batch.rewards[t] = static_cast<float>(reward);
      batch.ministeps[t] = Uniform01(rng) < 0.1 ? 0.0f : static_cast<float>(Uniform(rng, 0.0, 4.5));
    }
  }
  return batches;
}

}  // namespace sam::learner
