// Everything besides networks and replay that a checkpoint must hold for a resumed run to
// continue exactly: counters, generator states, and each environment slot's episode so far (its
// seed and actions, so that the episode can be replayed into a fresh instance).
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "learner/replay/replay_buffer.h"

namespace sam::learner {

struct SlotState {
  bool needs_reset = true;
  std::uint64_t episode_seed = 0;
  std::int64_t episodes_started = 0;  // on this slot; feeds the next episode's seed
  std::vector<int> episode_actions;   // actions since the reset, to replay on resume
  FrameId current_frame = kNoFrame;   // held reference to the current observation
  double episode_reward = 0.0;
  int episode_cubes = 0;
  double episode_distance_m = 0.0;
  int episode_steps = 0;
};

struct TrainingState {
  std::int64_t timestep = 0;  // transitions stored so far
  std::int64_t episodes = 0;  // completed episodes
  std::int64_t train_steps = 0;
  std::int64_t lost_episodes = 0;  // abandoned because an instance was lost
  std::mt19937_64 action_rng;      // exploration
  std::mt19937_64 replay_rng;      // minibatch sampling
  std::vector<SlotState> slots;
  std::vector<double> recent_cubes;  // last episodes' cubes, for the progress line
};

// The mean of recent_cubes; NaN while there is none.
double MeanRecentCubes(const TrainingState& state);

// Seed of a slot's n-th episode: a fixed mix of the run seed, the slot and n.
std::uint64_t EpisodeSeed(std::uint64_t run_seed, int slot, std::int64_t episode_index);

std::string TrainingStateToJson(const TrainingState& state);
TrainingState TrainingStateFromJson(const std::string& json);  // throws std::runtime_error

}  // namespace sam::learner
