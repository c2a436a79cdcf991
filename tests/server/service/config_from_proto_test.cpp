// Each way of setting a knob on the wire (preset, typed field, override, seed) reaches the sim, in
// that order. (That every knob has a typed field is env_config_wire_test's.)
#include <gtest/gtest.h>

#include "server/client/env_config_wire.h"
#include "server/service/config_from_proto.h"

namespace sam::service {
namespace {

TEST(ConfigFromProto, EmptyConfigIsTheServerDefaultPreset) {
  EXPECT_EQ(BuildEnvConfig(v1::EnvConfig(), std::nullopt, "LargeDivider"), sim::PresetConfig("LargeDivider"));
}

TEST(ConfigFromProto, PresetThenTypedFieldsThenOverridesThenSeed) {
  v1::EnvConfig wire;
  wire.set_env_name("LargeColumns");
  wire.set_num_cubes(7);
  wire.set_use_shortest_path_movement(false);
  wire.set_fixed_step_size(0.25);
  wire.set_obstacle_config("large_divider");
  auto* entry = wire.add_overrides();
  entry->set_key("num_cubes");
  entry->set_value("9");
  entry = wire.add_overrides();
  entry->set_key("fixed_step_size");
  entry->set_value("null");
  wire.set_random_seed(5);

  sim::EnvConfig expected = sim::PresetConfig("LargeColumns");
  expected.num_cubes = 9;
  expected.use_shortest_path_movement = false;
  expected.fixed_step_size.reset();
  expected.obstacle_config = sim::ObstacleConfig::kLargeDivider;
  expected.random_seed = 5;
  EXPECT_EQ(BuildEnvConfig(wire, std::nullopt, "SmallEmpty"), expected);
  expected.random_seed = 77;
  EXPECT_EQ(BuildEnvConfig(wire, 77, "SmallEmpty"), expected);
}

TEST(ConfigFromProto, ResolvedConfigRoundTripsThroughTheWire) {
  sim::EnvConfig config = sim::PresetConfig("SmallColumns");
  config.partial_rewards_scale = 0.0;
  config.fixed_step_size = 0.125;
  config.random_seed = 123456789012345ULL;
  v1::EnvConfig wire;
  sam::wire::EnvConfigToProto(config, &wire);
  wire.set_env_name("SmallEmpty");  // every knob is explicit, so the preset does not matter
  EXPECT_EQ(BuildEnvConfig(wire, std::nullopt, "SmallEmpty"), config);
}

TEST(ConfigFromProto, BadValuesThrowConfigErrorNamingThem) {
  v1::EnvConfig wire;
  wire.set_obstacle_config("spiral");
  try {
    BuildEnvConfig(wire, std::nullopt, "SmallEmpty");
    FAIL() << "obstacle_config 'spiral' was accepted";
  } catch (const sim::ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("spiral"), std::string::npos) << error.what();
  }
  v1::EnvConfig unknown;
  unknown.set_env_name("Moon");
  EXPECT_THROW(BuildEnvConfig(unknown, std::nullopt, "SmallEmpty"), sim::ConfigError);
  v1::EnvConfig invalid;
  invalid.set_inactivity_cutoff(0);
  EXPECT_THROW(BuildEnvConfig(invalid, std::nullopt, "SmallEmpty"), sim::ConfigError);
}

}  // namespace
}  // namespace sam::service
