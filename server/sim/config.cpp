#include "server/sim/config.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "server/sim/constants.h"
#include "server/sim/text_values.h"

namespace sam::sim {
namespace {

std::string Join(const std::vector<std::string>& names) { return JoinNames(names); }

std::string FormatDouble(double value) { return FormatDoubleText(value); }

[[noreturn]] void Fail(std::string_view key, std::string_view text, std::string_view why) {
  throw ConfigError("config key '" + ExcerptForMessage(key) + "': '" + ExcerptForMessage(text) + "' " +
                    std::string(why));
}

bool ParseBool(std::string_view key, std::string_view text) {
  if (text == "1") return true;
  if (text == "0") return false;
  if (auto value = ParseBoolText(text)) return *value;
  Fail(key, text, "is not a boolean (allowed: true, false)");
}

double ParseDouble(std::string_view key, std::string_view text) {
  if (auto value = ParseFiniteText(text)) return *value;
  Fail(key, text, "is not a finite number (magnitudes below 2.2e-308 other than 0 are refused too)");
}

template <typename Int>
Int ParseInteger(std::string_view key, std::string_view text) {
  if (auto value = ParseIntegerText<Int>(text)) return *value;
  Fail(key, text,
       "is not an integer in [" + std::to_string(std::numeric_limits<Int>::min()) + ", " +
           std::to_string(std::numeric_limits<Int>::max()) + "]");
}

bool IsNull(std::string_view text) { return IsNullText(text); }

struct KeyAccess {
  std::string name;
  std::function<void(EnvConfig&, std::string_view)> set;
  std::function<std::string(const EnvConfig&)> get;
};

#define SAM_BOOL_KEY(field)                                                                 \
  KeyAccess{#field, [](EnvConfig& c, std::string_view t) { c.field = ParseBool(#field, t); }, \
            [](const EnvConfig& c) { return std::string(c.field ? "true" : "false"); }}
#define SAM_DOUBLE_KEY(field)                                                                 \
  KeyAccess{#field, [](EnvConfig& c, std::string_view t) { c.field = ParseDouble(#field, t); }, \
            [](const EnvConfig& c) { return FormatDouble(c.field); }}
#define SAM_INT_KEY(field)                                                                          \
  KeyAccess{#field, [](EnvConfig& c, std::string_view t) { c.field = ParseInteger<int>(#field, t); }, \
            [](const EnvConfig& c) { return std::to_string(c.field); }}

const std::vector<KeyAccess>& KeyTable() {
  static const std::vector<KeyAccess> table = {
      SAM_DOUBLE_KEY(room_length),
      SAM_DOUBLE_KEY(room_width),
      SAM_INT_KEY(num_cubes),
      KeyAccess{"obstacle_config",
                [](EnvConfig& c, std::string_view t) { c.obstacle_config = ParseObstacleConfig(t); },
                [](const EnvConfig& c) { return std::string(ObstacleConfigName(c.obstacle_config)); }},
      SAM_BOOL_KEY(use_distance_to_receptacle_channel),
      SAM_DOUBLE_KEY(distance_to_receptacle_channel_scale),
      SAM_BOOL_KEY(use_shortest_path_to_receptacle_channel),
      SAM_BOOL_KEY(use_shortest_path_channel),
      SAM_DOUBLE_KEY(shortest_path_channel_scale),
      SAM_BOOL_KEY(use_position_channel),
      SAM_DOUBLE_KEY(position_channel_scale),
      SAM_DOUBLE_KEY(partial_rewards_scale),
      SAM_BOOL_KEY(use_shortest_path_partial_rewards),
      SAM_DOUBLE_KEY(collision_penalty),
      SAM_DOUBLE_KEY(nonmovement_penalty),
      SAM_BOOL_KEY(use_shortest_path_movement),
      KeyAccess{"fixed_step_size",
                [](EnvConfig& c, std::string_view t) {
                  if (IsNull(t)) {
                    c.fixed_step_size.reset();
                  } else {
                    c.fixed_step_size = ParseDouble("fixed_step_size", t);
                  }
                },
                [](const EnvConfig& c) {
                  return c.fixed_step_size ? FormatDouble(*c.fixed_step_size) : std::string("null");
                }},
      SAM_BOOL_KEY(use_steering_commands),
      SAM_INT_KEY(steering_commands_num_turns),
      SAM_DOUBLE_KEY(ministep_size),
      SAM_INT_KEY(inactivity_cutoff),
      KeyAccess{"random_seed",
                [](EnvConfig& c, std::string_view t) {
                  if (IsNull(t)) {
                    c.random_seed.reset();
                  } else {
                    c.random_seed = ParseInteger<std::uint64_t>("random_seed", t);
                  }
                },
                [](const EnvConfig& c) {
                  return c.random_seed ? std::to_string(*c.random_seed) : std::string("null");
                }},
  };
  return table;
}

#undef SAM_BOOL_KEY
#undef SAM_DOUBLE_KEY
#undef SAM_INT_KEY

const KeyAccess& FindKey(std::string_view key) {
  for (const auto& access : KeyTable()) {
    if (access.name == key) return access;
  }
  throw ConfigError("unknown config key '" + ExcerptForMessage(key) + "'" + DidYouMean(key, ConfigKeys()) +
                    "; allowed: " + Join(ConfigKeys()));
}

void RequirePositive(std::string_view key, double value) {
  if (!(value > 0)) {
    throw ConfigError("config key '" + std::string(key) + "' must be > 0, got " + FormatDouble(value));
  }
}

void RequireInRange(std::string_view key, double value, double min, double max) {
  if (!(value >= min && value <= max)) {
    throw ConfigError("config key '" + std::string(key) + "' must be in [" + FormatDouble(min) + ", " +
                      FormatDouble(max) + "], got " + FormatDouble(value));
  }
}

void RequireIntegerInRange(std::string_view key, long long value, long long min, long long max) {
  if (value < min || value > max) {
    throw ConfigError("config key '" + std::string(key) + "' must be in [" + std::to_string(min) + ", " +
                      std::to_string(max) + "], got " + std::to_string(value));
  }
}

}  // namespace

std::string_view ObstacleConfigName(ObstacleConfig config) {
  switch (config) {
    case ObstacleConfig::kSmallEmpty: return "small_empty";
    case ObstacleConfig::kSmallColumns: return "small_columns";
    case ObstacleConfig::kLargeColumns: return "large_columns";
    case ObstacleConfig::kLargeDivider: return "large_divider";
  }
  return "?";
}

ObstacleConfig ParseObstacleConfig(std::string_view name) {
  for (auto config : {ObstacleConfig::kSmallEmpty, ObstacleConfig::kSmallColumns, ObstacleConfig::kLargeColumns,
                      ObstacleConfig::kLargeDivider}) {
    if (ObstacleConfigName(config) == name) return config;
  }
  throw ConfigError("config key 'obstacle_config': unknown value '" + ExcerptForMessage(name) +
                    "' (allowed: small_empty, small_columns, large_columns, large_divider)");
}

const std::vector<std::string>& PresetNames() {
  static const std::vector<std::string> names = {"SmallEmpty", "SmallColumns", "LargeColumns", "LargeDivider"};
  return names;
}

EnvConfig PresetConfig(std::string_view env_name) {
  EnvConfig config;  // the defaults are the paper's "ours" settings for SmallEmpty
  if (env_name == "SmallEmpty") return config;
  if (env_name == "SmallColumns") {
    config.obstacle_config = ObstacleConfig::kSmallColumns;
    return config;
  }
  if (env_name == "LargeColumns" || env_name == "LargeDivider") {
    config.room_width = 1.0;
    config.num_cubes = 20;
    config.obstacle_config =
        env_name == "LargeColumns" ? ObstacleConfig::kLargeColumns : ObstacleConfig::kLargeDivider;
    return config;
  }
  throw ConfigError("unknown environment '" + ExcerptForMessage(env_name) + "'" + DidYouMean(env_name, PresetNames()) +
                    "; allowed: " + Join(PresetNames()));
}

const std::vector<std::string>& ConfigKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> names;
    for (const auto& access : KeyTable()) names.push_back(access.name);
    return names;
  }();
  return keys;
}

bool IsConfigKey(std::string_view key) {
  const auto& keys = ConfigKeys();
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

void SetConfigValue(EnvConfig& config, std::string_view key, std::string_view value) {
  FindKey(key).set(config, value);
}

std::string GetConfigValue(const EnvConfig& config, std::string_view key) { return FindKey(key).get(config); }

std::vector<std::pair<std::string, std::string>> ConfigToKeyValues(const EnvConfig& config) {
  std::vector<std::pair<std::string, std::string>> values;
  for (const auto& access : KeyTable()) values.emplace_back(access.name, access.get(config));
  return values;
}

int MaxCubesForRoom(double room_length_m, double room_width_m) {
  const double floor_m2 = room_length_m * room_width_m;
  const double by_area = kMaxCubeFloorFraction * floor_m2 / (kCubeWidth_m * kCubeWidth_m);
  return static_cast<int>(std::clamp(std::floor(by_area), 1.0, static_cast<double>(kMaxCubes)));
}

void ValidateConfig(const EnvConfig& config) {
  RequirePositive("room_length", config.room_length);
  RequirePositive("room_width", config.room_width);
  // The robot must fit in the room with room to turn, and the receptacle must fit in a corner.
  const double min_side_m = std::max(2.0 * kRobotRadius_m + 2.0 * kCubeWidth_m, kReceptacleWidth_m + 2.0 * kRobotRadius_m);
  if (config.room_length < min_side_m || config.room_width < min_side_m) {
    throw ConfigError("room " + FormatDouble(config.room_length) + " x " + FormatDouble(config.room_width) +
                      " m is too small for the robot: room_length and room_width must be >= " +
                      FormatDouble(min_side_m) + " m");
  }
  if (config.room_length > kMaxRoomSide_m || config.room_width > kMaxRoomSide_m) {
    throw ConfigError("room " + FormatDouble(config.room_length) + " x " + FormatDouble(config.room_width) +
                      " m is too large: room_length and room_width must be <= " + FormatDouble(kMaxRoomSide_m) +
                      " m");
  }
  if (config.room_length < config.room_width) {
    throw ConfigError("room_length (" + FormatDouble(config.room_length) + ") must be >= room_width (" +
                      FormatDouble(config.room_width) + ")");
  }
  const int max_cubes = MaxCubesForRoom(config.room_length, config.room_width);
  if (config.num_cubes < 1 || config.num_cubes > max_cubes) {
    throw ConfigError("config key 'num_cubes' must be in [1, " + std::to_string(max_cubes) + "] for a " +
                      FormatDouble(config.room_length) + " x " + FormatDouble(config.room_width) +
                      " m room (cubes may cover at most " + FormatDouble(kMaxCubeFloorFraction * 100) +
                      "% of the floor, and never more than " + std::to_string(kMaxCubes) + "), got " +
                      std::to_string(config.num_cubes));
  }
  if (config.obstacle_config == ObstacleConfig::kLargeDivider) {
    const double divider_margin_m = (2.0 + std::sqrt(2.0)) * kRoundedCornerWidth_m + kDividerThickness_m / 2;
    if (config.room_width <= 2.0 * divider_margin_m || config.room_length < kDividerLength_m) {
      throw ConfigError("obstacle_config 'large_divider' needs room_length >= " + FormatDouble(kDividerLength_m) +
                        " and room_width > " + FormatDouble(2.0 * divider_margin_m) + " m, got " +
                        FormatDouble(config.room_length) + " x " + FormatDouble(config.room_width));
    }
  }
  RequireInRange("distance_to_receptacle_channel_scale", config.distance_to_receptacle_channel_scale, 0, kMaxScale);
  RequireInRange("shortest_path_channel_scale", config.shortest_path_channel_scale, 0, kMaxScale);
  RequireInRange("position_channel_scale", config.position_channel_scale, 0, kMaxScale);
  RequireInRange("partial_rewards_scale", config.partial_rewards_scale, 0, kMaxScale);
  RequireInRange("collision_penalty", config.collision_penalty, 0, kMaxScale);
  RequireInRange("nonmovement_penalty", config.nonmovement_penalty, 0, kMaxScale);
  RequireInRange("ministep_size", config.ministep_size, kMinLength_m, kMaxRoomSide_m);
  if (config.fixed_step_size) RequireInRange("fixed_step_size", *config.fixed_step_size, kMinLength_m, kMaxRoomSide_m);
  RequireIntegerInRange("inactivity_cutoff", config.inactivity_cutoff, 1, kMaxInactivityCutoff);
  if (config.use_steering_commands) {
    RequireIntegerInRange("steering_commands_num_turns", config.steering_commands_num_turns, 1, 360);
    if (!config.fixed_step_size) {
      throw ConfigError("use_steering_commands needs fixed_step_size (the step length in metres), got null");
    }
  }
}

}  // namespace sam::sim
