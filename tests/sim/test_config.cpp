#include "server/sim/config.h"

#include <gtest/gtest.h>

#include "server/sim/environment.h"

namespace sam::sim {
namespace {

std::string ErrorOf(const EnvConfig& config) {
  try {
    ValidateConfig(config);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(Config, PresetsSetThePaperValues) {
  const EnvConfig small_empty = PresetConfig("SmallEmpty");
  EXPECT_DOUBLE_EQ(small_empty.room_length, 1.0);
  EXPECT_DOUBLE_EQ(small_empty.room_width, 0.5);
  EXPECT_EQ(small_empty.num_cubes, 10);
  EXPECT_EQ(small_empty.obstacle_config, ObstacleConfig::kSmallEmpty);
  EXPECT_TRUE(small_empty.use_shortest_path_channel);
  EXPECT_TRUE(small_empty.use_shortest_path_to_receptacle_channel);
  EXPECT_FALSE(small_empty.use_distance_to_receptacle_channel);
  EXPECT_TRUE(small_empty.use_shortest_path_movement);
  EXPECT_TRUE(small_empty.use_shortest_path_partial_rewards);
  EXPECT_DOUBLE_EQ(small_empty.partial_rewards_scale, 2.0);
  EXPECT_EQ(small_empty.inactivity_cutoff, 100);

  EXPECT_EQ(PresetConfig("SmallColumns").obstacle_config, ObstacleConfig::kSmallColumns);
  const EnvConfig large_columns = PresetConfig("LargeColumns");
  EXPECT_DOUBLE_EQ(large_columns.room_width, 1.0);
  EXPECT_EQ(large_columns.num_cubes, 20);
  EXPECT_EQ(large_columns.obstacle_config, ObstacleConfig::kLargeColumns);
  EXPECT_EQ(PresetConfig("LargeDivider").obstacle_config, ObstacleConfig::kLargeDivider);
  for (const auto& name : PresetNames()) EXPECT_NO_THROW(ValidateConfig(PresetConfig(name))) << name;
}

TEST(Config, UnknownPresetNamesTheAllowedOnes) {
  try {
    PresetConfig("MediumEmpty");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("MediumEmpty"), std::string::npos) << message;
    EXPECT_NE(message.find("LargeDivider"), std::string::npos) << message;
  }
}

TEST(Config, KeysRoundTripThroughText) {
  EnvConfig config;
  SetConfigValue(config, "room_width", "0.75");
  SetConfigValue(config, "num_cubes", "7");
  SetConfigValue(config, "obstacle_config", "large_divider");
  SetConfigValue(config, "fixed_step_size", "0.25");
  SetConfigValue(config, "use_steering_commands", "true");
  SetConfigValue(config, "random_seed", "42");
  EXPECT_DOUBLE_EQ(config.room_width, 0.75);
  EXPECT_EQ(config.num_cubes, 7);
  EXPECT_EQ(config.obstacle_config, ObstacleConfig::kLargeDivider);
  EXPECT_EQ(config.fixed_step_size, 0.25);
  EXPECT_TRUE(config.use_steering_commands);
  EXPECT_EQ(config.random_seed, 42u);
  SetConfigValue(config, "fixed_step_size", "null");
  EXPECT_FALSE(config.fixed_step_size.has_value());

  EnvConfig copy;
  for (const auto& [key, value] : ConfigToKeyValues(config)) SetConfigValue(copy, key, value);
  EXPECT_EQ(copy, config);
  EXPECT_EQ(ConfigKeys().size(), 22u);
  for (const auto& key : ConfigKeys()) EXPECT_TRUE(IsConfigKey(key)) << key;
  EXPECT_FALSE(IsConfigKey("num_boxes"));
}

TEST(Config, BadKeysAndValuesNameThemselves) {
  EnvConfig config;
  auto message_of = [&](const char* key, const char* value) {
    try {
      SetConfigValue(config, key, value);
    } catch (const ConfigError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_NE(message_of("num_boxes", "3").find("unknown config key 'num_boxes'"), std::string::npos);
  EXPECT_NE(message_of("num_boxes", "3").find("num_cubes"), std::string::npos) << "lists the allowed keys";
  EXPECT_NE(message_of("num_cubes", "ten").find("'ten' is not an integer"), std::string::npos);
  EXPECT_NE(message_of("use_shortest_path_channel", "maybe").find("not a boolean"), std::string::npos);
  EXPECT_NE(message_of("room_length", "1.0x").find("not a finite number"), std::string::npos);
  EXPECT_NE(message_of("obstacle_config", "huge").find("small_columns"), std::string::npos);
}

TEST(Config, ImpossibleValuesAreRejectedWithTheirValue) {
  EnvConfig no_cubes;
  no_cubes.num_cubes = 0;
  EXPECT_NE(ErrorOf(no_cubes).find("num_cubes"), std::string::npos);
  EXPECT_NE(ErrorOf(no_cubes).find("got 0"), std::string::npos);

  EnvConfig tiny_room;
  tiny_room.room_length = 0.1;
  tiny_room.room_width = 0.1;
  EXPECT_NE(ErrorOf(tiny_room).find("too small for the robot"), std::string::npos) << ErrorOf(tiny_room);

  EnvConfig negative_scale;
  negative_scale.shortest_path_channel_scale = -1;
  EXPECT_NE(ErrorOf(negative_scale).find("shortest_path_channel_scale"), std::string::npos);

  EnvConfig steering_without_step;
  steering_without_step.use_steering_commands = true;
  EXPECT_NE(ErrorOf(steering_without_step).find("fixed_step_size"), std::string::npos);

  EnvConfig narrow_divider = PresetConfig("LargeDivider");
  narrow_divider.room_width = 0.5;
  EXPECT_NE(ErrorOf(narrow_divider).find("large_divider"), std::string::npos);

  EXPECT_THROW(Environment{no_cubes}, ConfigError);
}

}  // namespace
}  // namespace sam::sim
