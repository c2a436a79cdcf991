// Every knob of one simulated environment, named as the authors' experiment files name them,
// the four paper presets, and validation whose errors name the offending key and value.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/sim/config_field.h"
#include "server/sim/config_value.h"

namespace sam::sim {

enum class ObstacleConfig { kSmallEmpty, kSmallColumns, kLargeColumns, kLargeDivider };

std::string_view ObstacleConfigName(ObstacleConfig config);  // "small_empty", ...

struct EnvConfig {
  // Room
  double room_length = 1.0;  // metres, along x
  double room_width = 0.5;   // metres, along y
  int num_cubes = 10;
  ObstacleConfig obstacle_config = ObstacleConfig::kSmallEmpty;

  // State representation
  bool use_distance_to_receptacle_channel = false;
  double distance_to_receptacle_channel_scale = 0.25;
  bool use_shortest_path_to_receptacle_channel = true;
  bool use_shortest_path_channel = true;
  double shortest_path_channel_scale = 0.25;
  bool use_position_channel = false;
  double position_channel_scale = 0.25;

  // Rewards (partial_rewards_scale 0 is the "no partial rewards" mode)
  double partial_rewards_scale = 2.0;
  bool use_shortest_path_partial_rewards = true;
  double collision_penalty = 0.25;
  double nonmovement_penalty = 0.25;

  // Movement
  bool use_shortest_path_movement = true;
  std::optional<double> fixed_step_size;  // metres; null = go to the chosen pixel
  bool use_steering_commands = false;
  int steering_commands_num_turns = 4;

  // Episode
  double ministep_size = 0.25;  // metres
  int inactivity_cutoff = 100;  // steps without a delivered cube
  // false: the authors' starts (robot clear of the walls, cubes outside the receptacle, both
  // possibly inside a column or the divider); true: every start also clear of every obstacle.
  bool spawn_clear_of_obstacles = false;
  std::optional<std::uint64_t> random_seed;  // null = seed 0

  bool operator==(const EnvConfig&) const = default;
};

// The paper's environments: "SmallEmpty", "SmallColumns", "LargeColumns", "LargeDivider".
const std::vector<std::string>& PresetNames();
EnvConfig PresetConfig(std::string_view env_name);  // throws ConfigError listing the names

// Every key, in the order of the struct: the one table that text, YAML, JSON and the
// sam.v1.EnvConfig fields of the same names are read and written through.
const std::vector<ConfigField<EnvConfig>>& EnvConfigFields();

// Key/value access shared by YAML files, gRPC requests and --set flags.
const std::vector<std::string>& ConfigKeys();
bool IsConfigKey(std::string_view key);
// Parses `value` ("true", "0.25", "null", "large_columns", ...) into `key` as ParseValueText
// does; throws ConfigError (an unknown key's message lists the keys and the closest one).
void SetConfigValue(EnvConfig& config, std::string_view key, std::string_view value);
std::string GetConfigValue(const EnvConfig& config, std::string_view key);  // same text form
std::vector<std::pair<std::string, std::string>> ConfigToKeyValues(const EnvConfig& config);

// The bounds ValidateConfig enforces, so that every config it accepts builds and steps in
// bounded time and memory and gives finite observations and rewards.
inline constexpr double kMaxRoomSide_m = 20.0;        // room_length, room_width
inline constexpr double kMaxCubeFloorFraction = 0.2;  // cubes cover at most this much floor
inline constexpr int kMaxCubes = 200;                 // whatever the room
inline constexpr double kMaxScale = 100.0;            // channel scales, reward scale, penalties
inline constexpr double kMinLength_m = 0.001;         // ministep_size, fixed_step_size
inline constexpr int kMaxInactivityCutoff = 1000000;
// The most cubes a room of this size may hold (at least 1).
int MaxCubesForRoom(double room_length_m, double room_width_m);

// Throws ConfigError naming the first impossible value (no cubes, room too small, negative scale...).
void ValidateConfig(const EnvConfig& config);

}  // namespace sam::sim
