#include "learner/replay/training_state.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace sam::learner {
namespace {

std::string RngToText(const std::mt19937_64& rng) {
  std::ostringstream out;
  out << rng;
  return out.str();
}
std::mt19937_64 RngFromText(const std::string& text) {
  std::mt19937_64 rng;
  std::istringstream in(text);
  in >> rng;
  if (!in) throw std::runtime_error("checkpoint holds a malformed generator state");
  return rng;
}

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace

double MeanRecentCubes(const TrainingState& state) {
  if (state.recent_cubes.empty()) return std::nan("");
  return std::accumulate(state.recent_cubes.begin(), state.recent_cubes.end(), 0.0) / state.recent_cubes.size();
}

std::uint64_t EpisodeSeed(std::uint64_t run_seed, int slot, std::int64_t episode_index) {
  return SplitMix64(SplitMix64(SplitMix64(run_seed) ^ static_cast<std::uint64_t>(slot)) ^
                    static_cast<std::uint64_t>(episode_index));
}

std::string TrainingStateToJson(const TrainingState& state) {
  nlohmann::json json;
  json["timestep"] = state.timestep;
  json["episodes"] = state.episodes;
  json["train_steps"] = state.train_steps;
  json["lost_episodes"] = state.lost_episodes;
  json["action_rng"] = RngToText(state.action_rng);
  json["replay_rng"] = RngToText(state.replay_rng);
  json["recent_cubes"] = state.recent_cubes;
  json["slots"] = nlohmann::json::array();
  for (const SlotState& slot : state.slots) {
    json["slots"].push_back({{"needs_reset", slot.needs_reset},
                             {"episode_seed", slot.episode_seed},
                             {"episodes_started", slot.episodes_started},
                             {"episode_actions", slot.episode_actions},
                             {"current_frame", slot.current_frame},
                             {"episode_reward", slot.episode_reward},
                             {"episode_cubes", slot.episode_cubes},
                             {"episode_distance_m", slot.episode_distance_m},
                             {"episode_steps", slot.episode_steps}});
  }
  return json.dump(1);
}

TrainingState TrainingStateFromJson(const std::string& text) {
  try {
    const nlohmann::json json = nlohmann::json::parse(text);
    TrainingState state;
    state.timestep = json.at("timestep");
    state.episodes = json.at("episodes");
    state.train_steps = json.at("train_steps");
    state.lost_episodes = json.at("lost_episodes");
    state.action_rng = RngFromText(json.at("action_rng"));
    state.replay_rng = RngFromText(json.at("replay_rng"));
    state.recent_cubes = json.at("recent_cubes").get<std::vector<double>>();
    for (const auto& s : json.at("slots")) {
      SlotState slot;
      slot.needs_reset = s.at("needs_reset");
      slot.episode_seed = s.at("episode_seed");
      slot.episodes_started = s.at("episodes_started");
      slot.episode_actions = s.at("episode_actions").get<std::vector<int>>();
      slot.current_frame = s.at("current_frame");
      slot.episode_reward = s.at("episode_reward");
      slot.episode_cubes = s.at("episode_cubes");
      slot.episode_distance_m = s.at("episode_distance_m");
      slot.episode_steps = s.at("episode_steps");
      state.slots.push_back(std::move(slot));
    }
    return state;
  } catch (const nlohmann::json::exception& error) {
    throw std::runtime_error(std::string("checkpoint state.json is malformed: ") + error.what());
  }
}

}  // namespace sam::learner
