#include "server/sim/config.h"

#include <algorithm>
#include <cmath>

#include "server/sim/constants.h"
#include "server/sim/text_values.h"

namespace sam::sim {
namespace {

std::string Join(const std::vector<std::string>& names) { return JoinNames(names); }

std::string FormatDouble(double value) { return FormatDoubleText(value); }

std::vector<std::pair<std::string, ObstacleConfig>> ObstacleConfigNames() {
  std::vector<std::pair<std::string, ObstacleConfig>> names;
  for (auto config : {ObstacleConfig::kSmallEmpty, ObstacleConfig::kSmallColumns, ObstacleConfig::kLargeColumns,
                      ObstacleConfig::kLargeDivider}) {
    names.emplace_back(std::string(ObstacleConfigName(config)), config);
  }
  return names;
}

const ConfigField<EnvConfig>& FindKey(std::string_view key) {
  if (const auto* field = FindField(EnvConfigFields(), key)) return *field;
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

const std::vector<ConfigField<EnvConfig>>& EnvConfigFields() {
  using C = EnvConfig;
  static const std::vector<ConfigField<EnvConfig>> table = {
      MemberField("room_length", &C::room_length, "metres, along x"),
      MemberField("room_width", &C::room_width, "metres, along y; at most room_length"),
      MemberField("num_cubes", &C::num_cubes, "cubes at the start of an episode"),
      EnumField("obstacle_config", &C::obstacle_config, "the room's obstacles", ObstacleConfigNames()),
      MemberField("use_distance_to_receptacle_channel", &C::use_distance_to_receptacle_channel,
                  "a Euclidean distance-to-receptacle channel"),
      MemberField("distance_to_receptacle_channel_scale", &C::distance_to_receptacle_channel_scale,
                  "scale of the distance-to-receptacle channels"),
      MemberField("use_shortest_path_to_receptacle_channel", &C::use_shortest_path_to_receptacle_channel,
                  "the distance-to-receptacle channel follows shortest paths"),
      MemberField("use_shortest_path_channel", &C::use_shortest_path_channel, "a shortest-path-from-robot channel"),
      MemberField("shortest_path_channel_scale", &C::shortest_path_channel_scale,
                  "scale of the shortest-path-from-robot channel"),
      MemberField("use_position_channel", &C::use_position_channel, "two position channels (steering baseline)"),
      MemberField("position_channel_scale", &C::position_channel_scale, "scale of the position channels"),
      MemberField("partial_rewards_scale", &C::partial_rewards_scale, "0 = no partial rewards"),
      MemberField("use_shortest_path_partial_rewards", &C::use_shortest_path_partial_rewards,
                  "partial rewards measure shortest-path distance"),
      MemberField("collision_penalty", &C::collision_penalty, "subtracted on a collision"),
      MemberField("nonmovement_penalty", &C::nonmovement_penalty, "subtracted when the robot does not move"),
      MemberField("use_shortest_path_movement", &C::use_shortest_path_movement,
                  "drive along the shortest path to the chosen pixel"),
      MemberField("fixed_step_size", &C::fixed_step_size, "metres per step; null = go to the chosen pixel"),
      MemberField("use_steering_commands", &C::use_steering_commands,
                  "steering commands instead of a spatial action map"),
      MemberField("steering_commands_num_turns", &C::steering_commands_num_turns, "turn directions to choose from"),
      MemberField("ministep_size", &C::ministep_size, "metres per ministep"),
      MemberField("inactivity_cutoff", &C::inactivity_cutoff, "steps without a delivered cube that end an episode"),
      MemberField("spawn_clear_of_obstacles", &C::spawn_clear_of_obstacles,
                  "starts clear of columns and the divider too (false: the authors' starts, which may overlap them)"),
      MemberField("random_seed", &C::random_seed, "the instance's generator seed; null = 0"),
  };
  return table;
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
    config.obstacle_config = env_name == "LargeColumns" ? ObstacleConfig::kLargeColumns : ObstacleConfig::kLargeDivider;
    return config;
  }
  throw ConfigError("unknown environment '" + ExcerptForMessage(env_name) + "'" + DidYouMean(env_name, PresetNames()) +
                    "; allowed: " + Join(PresetNames()));
}

const std::vector<std::string>& ConfigKeys() {
  static const std::vector<std::string> keys = FieldNames(EnvConfigFields());
  return keys;
}

bool IsConfigKey(std::string_view key) {
  const auto& keys = ConfigKeys();
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

void SetConfigValue(EnvConfig& config, std::string_view key, std::string_view value) {
  SetFieldFromText(FindKey(key), config, value);
}

std::string GetConfigValue(const EnvConfig& config, std::string_view key) { return FieldText(FindKey(key), config); }

std::vector<std::pair<std::string, std::string>> ConfigToKeyValues(const EnvConfig& config) {
  std::vector<std::pair<std::string, std::string>> values;
  for (const auto& field : EnvConfigFields()) values.emplace_back(field.spec.name, FieldText(field, config));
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
  const double min_side_m =
      std::max(2.0 * kRobotRadius_m + 2.0 * kCubeWidth_m, kReceptacleWidth_m + 2.0 * kRobotRadius_m);
  if (config.room_length < min_side_m || config.room_width < min_side_m) {
    throw ConfigError(
        "room " + FormatDouble(config.room_length) + " x " + FormatDouble(config.room_width) +
        " m is too small for the robot: room_length and room_width must be >= " + FormatDouble(min_side_m) + " m");
  }
  if (config.room_length > kMaxRoomSide_m || config.room_width > kMaxRoomSide_m) {
    throw ConfigError("room " + FormatDouble(config.room_length) + " x " + FormatDouble(config.room_width) +
                      " m is too large: room_length and room_width must be <= " + FormatDouble(kMaxRoomSide_m) + " m");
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
