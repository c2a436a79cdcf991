// sim::EnvConfig on the wire: every key travels as its typed sam.v1.EnvConfig field and
// reads back bit-exactly after serialisation; what the client sends builds exactly the config
// it was made from, whatever preset the server defaults to; the contract check catches a key
// without a field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "server/client/env_config_wire.h"
#include "server/service/config_from_proto.h"
#include "tests/server/sim/config_value_samples.h"

namespace sam::wire {
namespace {

using sim::testing::BitIdentical;
using sim::testing::SampleValues;

v1::EnvConfig ThroughTheWire(const v1::EnvConfig& sent) {
  v1::EnvConfig received;
  EXPECT_TRUE(received.ParseFromString(sent.SerializeAsString()));
  return received;
}

TEST(EnvConfigWire, EveryKeyRoundTripsThroughItsTypedFieldBitExactly) {
  for (const auto& field : sim::EnvConfigFields()) {
    ASSERT_NE(ProtoFieldFor(field.spec), nullptr) << field.spec.name;
    for (const sim::ConfigValue& value : SampleValues(field.spec)) {
      v1::EnvConfig wire;
      SetProtoField(&wire, field.spec, value);
      EXPECT_TRUE(BitIdentical(ProtoFieldValue(ThroughTheWire(wire), field.spec), value)) << field.spec.name;
    }
    v1::EnvConfig absent;
    EXPECT_TRUE(BitIdentical(ProtoFieldValue(absent, field.spec), std::monostate{})) << field.spec.name;
  }
}

// A valid config whose doubles a %.17g or float round trip would have had to get right.
sim::EnvConfig HardConfig() {
  sim::EnvConfig config = sim::PresetConfig("LargeColumns");
  config.room_length = std::nextafter(1.0, 2.0);
  config.room_width = std::nextafter(1.0, 0.0);
  config.collision_penalty = 0.1;
  config.partial_rewards_scale = 1e-300;
  config.position_channel_scale = std::numeric_limits<double>::min();
  config.ministep_size = std::nextafter(0.25, 0.0);
  config.num_cubes = 7;
  config.use_shortest_path_channel = false;
  config.random_seed = std::numeric_limits<std::uint64_t>::max();
  return config;
}

TEST(EnvConfigWire, TheClientsRequestBuildsExactlyItsConfigWhateverTheServerDefault) {
  sim::EnvConfig config = HardConfig();
  sim::ValidateConfig(config);
  for (const std::string& server_default : sim::PresetNames()) {
    const v1::EnvConfig received = ThroughTheWire(EnvConfigRequest(config));
    EXPECT_EQ(service::BuildEnvConfig(received, std::nullopt, server_default), config) << server_default;
  }
  // Null knobs: no typed field (presence cannot say null), one "null" override each.
  const v1::EnvConfig request = EnvConfigRequest(config);
  EXPECT_FALSE(request.has_fixed_step_size());
  ASSERT_EQ(request.overrides_size(), 1);
  EXPECT_EQ(request.overrides(0).key(), "fixed_step_size");
  EXPECT_EQ(request.overrides(0).value(), "null");
  EXPECT_EQ(request.room_length(), std::nextafter(1.0, 2.0));
}

TEST(EnvConfigWire, TheResolvedConfigRoundTripsBitExactly) {
  const sim::EnvConfig config = HardConfig();
  v1::EnvConfig wire;
  EnvConfigToProto(config, &wire);
  EXPECT_EQ(wire.overrides_size(), 0) << "a response carries typed fields only";
  EXPECT_EQ(service::BuildEnvConfig(ThroughTheWire(wire), std::nullopt, "LargeColumns"), config);
}

TEST(EnvConfigWire, TextKnobsBecomeTypedFieldsAndTheLastSettingWins) {
  v1::EnvConfig wire;
  SetProtoFieldFromText(&wire, "collision_penalty", "0.1");
  SetProtoFieldFromText(&wire, "use_position_channel", "1");
  SetProtoFieldFromText(&wire, "obstacle_config", "large_divider");
  EXPECT_EQ(wire.collision_penalty(), 0.1);
  EXPECT_TRUE(wire.use_position_channel());
  EXPECT_EQ(wire.obstacle_config(), "large_divider");
  EXPECT_EQ(wire.overrides_size(), 0);

  SetProtoFieldFromText(&wire, "fixed_step_size", "0.25");
  SetProtoFieldFromText(&wire, "fixed_step_size", "null");
  EXPECT_FALSE(wire.has_fixed_step_size());
  ASSERT_EQ(wire.overrides_size(), 1);
  SetProtoFieldFromText(&wire, "fixed_step_size", "0.5");
  EXPECT_EQ(wire.fixed_step_size(), 0.5);
  EXPECT_EQ(wire.overrides_size(), 0) << "an earlier null must not outlive a later value";

  try {
    SetProtoFieldFromText(&wire, "num_cube", "3");
    FAIL() << "unknown key accepted";
  } catch (const sim::ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("did you mean 'num_cubes'"), std::string::npos) << error.what();
  }
  EXPECT_THROW(SetProtoFieldFromText(&wire, "num_cubes", "ten"), sim::ConfigError);
}

TEST(EnvConfigWire, TheContractCheckCatchesAKeyWithoutItsField) {
  std::vector<sim::FieldSpec> specs = EnvConfigSpecs();
  EXPECT_EQ(KeysMissingFromProto(specs), std::vector<std::string>{});
  EXPECT_EQ(ProtoFieldsNotKeys(specs), std::vector<std::string>{});
  specs.push_back(sim::FieldSpec{"num_boxes", sim::ValueType::kInt32, false, {}, ""});
  EXPECT_EQ(KeysMissingFromProto(specs), std::vector<std::string>{"num_boxes"});
  // A field of the same name but another type is as good as missing.
  std::vector<sim::FieldSpec> retyped = EnvConfigSpecs();
  for (auto& spec : retyped) {
    if (spec.name == "num_cubes") spec.type = sim::ValueType::kDouble;
  }
  EXPECT_EQ(KeysMissingFromProto(retyped), std::vector<std::string>{"num_cubes"});
  // And a field no key names is reported the other way.
  std::vector<sim::FieldSpec> fewer = EnvConfigSpecs();
  fewer.pop_back();
  EXPECT_EQ(ProtoFieldsNotKeys(fewer), std::vector<std::string>{EnvConfigSpecs().back().name});
}

TEST(EnvConfigWire, TypedFieldsAreCheckedAsText) {
  v1::EnvConfig wire;
  wire.set_collision_penalty(std::nan(""));
  try {
    service::BuildEnvConfig(wire, std::nullopt, "SmallEmpty");
    FAIL() << "NaN accepted";
  } catch (const sim::ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("'collision_penalty'"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("is not a finite number"), std::string::npos) << error.what();
  }
  v1::EnvConfig subnormal;
  subnormal.set_ministep_size(1e-310);
  EXPECT_THROW(service::BuildEnvConfig(subnormal, std::nullopt, "SmallEmpty"), sim::ConfigError);
}

}  // namespace
}  // namespace sam::wire
