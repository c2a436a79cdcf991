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
  EXPECT_EQ(ConfigKeys().size(), 23u);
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

TEST(Config, EveryNumericKnobHasAFiniteRangeAndTheMessageSaysIt) {
  struct Case {
    const char* key;
    const char* too_big;
    const char* allowed;
  };
  for (const Case& c :
       {Case{"distance_to_receptacle_channel_scale", "1e308", "[0, 100]"},
        Case{"shortest_path_channel_scale", "101", "[0, 100]"}, Case{"position_channel_scale", "1e10", "[0, 100]"},
        Case{"partial_rewards_scale", "1e300", "[0, 100]"}, Case{"collision_penalty", "1000", "[0, 100]"},
        Case{"nonmovement_penalty", "1e200", "[0, 100]"}, Case{"ministep_size", "1e300", "[0.001, 20]"},
        Case{"fixed_step_size", "30", "[0.001, 20]"}, Case{"inactivity_cutoff", "2000000", "[1, 1000000]"}}) {
    EnvConfig config;
    SetConfigValue(config, c.key, c.too_big);
    const std::string message = ErrorOf(config);
    EXPECT_NE(message.find(c.key), std::string::npos) << message;
    EXPECT_NE(message.find(c.allowed), std::string::npos) << message;
  }
  EnvConfig tiny_ministep;
  tiny_ministep.ministep_size = 1e-300;  // would make ministeps per step infinite
  EXPECT_NE(ErrorOf(tiny_ministep).find("ministep_size"), std::string::npos);
}

TEST(Config, CubesAreBoundedByTheRoomTheyAreIn) {
  EXPECT_EQ(MaxCubesForRoom(1.0, 0.5), 51);  // 20% of 0.5 m2 in 4.4 cm cubes
  EXPECT_EQ(MaxCubesForRoom(1.0, 1.0), 103);
  EXPECT_EQ(MaxCubesForRoom(20.0, 20.0), kMaxCubes);
  EnvConfig crowded;
  crowded.num_cubes = 1000;
  const std::string message = ErrorOf(crowded);
  EXPECT_NE(message.find("[1, 51]"), std::string::npos) << message;
  EXPECT_NE(message.find("1 x 0.5 m room"), std::string::npos) << message;
  crowded.num_cubes = 51;
  EXPECT_EQ(ErrorOf(crowded), "");
}

TEST(Config, EveryValueTheParserAcceptsPrintsBackAsItself) {
  EnvConfig config;
  // Subnormal magnitudes: accepted, they could not be written back by every reader (stod).
  for (const char* text : {"1e-310", "-4.9e-324", "2e-308"}) {
    EXPECT_THROW(SetConfigValue(config, "collision_penalty", text), ConfigError) << text;
  }
  EXPECT_NO_THROW(SetConfigValue(config, "collision_penalty", "0"));
  EXPECT_NO_THROW(SetConfigValue(config, "collision_penalty", "2.3e-308"));
  EXPECT_EQ(std::stod(GetConfigValue(config, "collision_penalty")), config.collision_penalty);
  // Integers out of their type's range are refused, never wrapped (2^64 used to become 0).
  EXPECT_THROW(SetConfigValue(config, "random_seed", "18446744073709551616"), ConfigError);
  EXPECT_THROW(SetConfigValue(config, "random_seed", "1.8446744073709552e19"), ConfigError);
  EXPECT_THROW(SetConfigValue(config, "random_seed", "-1"), ConfigError);
  SetConfigValue(config, "random_seed", "18446744073709551615");
  EXPECT_EQ(*config.random_seed, 18446744073709551615ull);
  EXPECT_THROW(SetConfigValue(config, "num_cubes", "2147483648"), ConfigError);
  EXPECT_THROW(SetConfigValue(config, "num_cubes", "2147483648.0"), ConfigError);
  SetConfigValue(config, "num_cubes", "2147483647");
  // Every accepted value reads back through the text form.
  for (const auto& [key, text] : ConfigToKeyValues(config)) {
    EnvConfig copy;
    EXPECT_NO_THROW(SetConfigValue(copy, key, text)) << key << " = " << text;
  }
}

TEST(Config, HugeTextsAreQuotedShortInMessages) {
  EnvConfig config;
  const std::string huge(20000, '7');
  try {
    SetConfigValue(config, std::string(20000, 'k'), "1");
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_LT(std::string(error.what()).size(), 2000u);
    EXPECT_NE(std::string(error.what()).find("20000 bytes"), std::string::npos);
  }
  try {
    SetConfigValue(config, "num_cubes", huge);
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_LT(std::string(error.what()).size(), 1000u);
  }
  EXPECT_THROW(PresetConfig(huge), ConfigError);
}

}  // namespace
}  // namespace sam::sim
