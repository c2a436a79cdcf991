// The environment's config table and the one value parser: every key reads back bit-exactly
// from its text and JSON forms, each row reaches its own member, and booleans, nulls and
// out-of-range values mean one thing wherever they are read.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "server/sim/config.h"
#include "server/sim/text_values.h"
#include "tests/server/sim/config_value_samples.h"

namespace sam::sim {
namespace {

using testing::BitIdentical;
using testing::SampleValues;

TEST(ConfigTable, EveryKeyRoundTripsThroughTextAndJsonBitExactly) {
  int checked = 0;
  for (const auto& field : EnvConfigFields()) {
    for (const ConfigValue& value : SampleValues(field.spec)) {
      EnvConfig config;
      SetField(field, config, value);
      ASSERT_TRUE(BitIdentical(field.get(config), value)) << field.spec.name;

      const std::string text = FieldText(field, config);
      EnvConfig from_text;
      SetConfigValue(from_text, field.spec.name, text);
      EXPECT_TRUE(BitIdentical(field.get(from_text), value)) << field.spec.name << " = " << text;

      const std::string json = ValueToJson(field.get(config)).dump();
      EnvConfig from_json;
      SetField(field, from_json, ValueFromJson(field.spec, nlohmann::json::parse(json)));
      EXPECT_TRUE(BitIdentical(field.get(from_json), value)) << field.spec.name << " = " << json;
      ++checked;
    }
  }
  EXPECT_GT(checked, 3 * static_cast<int>(EnvConfigFields().size()) / 2);
}

TEST(ConfigTable, EachRowReachesItsOwnMemberAndNoOther) {
  ASSERT_EQ(EnvConfigFields().size(), ConfigKeys().size());
  const EnvConfig defaults;
  for (const auto& field : EnvConfigFields()) {
    EXPECT_FALSE(field.spec.doc.empty()) << field.spec.name << " has no doc line";
    // The last sample differs from every default (a limit, a last allowed name, or null).
    std::vector<ConfigValue> samples = SampleValues(field.spec);
    const auto changed = std::find_if(samples.rbegin(), samples.rend(),
                                      [&](const ConfigValue& v) { return !BitIdentical(v, field.get(defaults)); });
    ASSERT_NE(changed, samples.rend()) << field.spec.name;
    EnvConfig config;
    SetField(field, config, *changed);
    EXPECT_NE(config, defaults) << field.spec.name;
    for (const auto& other : EnvConfigFields()) {
      if (&other == &field) continue;
      EXPECT_TRUE(BitIdentical(other.get(config), other.get(defaults)))
          << field.spec.name << " moved " << other.spec.name;
    }
  }
}

TEST(ConfigTable, BooleansHaveOneSetOfSpellings) {
  for (const char* yes : {"true", "True", "TRUE", "1"}) {
    EnvConfig config;
    SetConfigValue(config, "use_position_channel", yes);
    EXPECT_TRUE(config.use_position_channel) << yes;
  }
  for (const char* no : {"false", "False", "FALSE", "0"}) {
    EnvConfig config;
    config.use_shortest_path_channel = true;
    SetConfigValue(config, "use_shortest_path_channel", no);
    EXPECT_FALSE(config.use_shortest_path_channel) << no;
  }
  for (const char* refused : {"yes", "no", "on", "off", "2", "-1", "tRuE", "", "null", "1.0"}) {
    EnvConfig config;
    try {
      SetConfigValue(config, "use_position_channel", refused);
      ADD_FAILURE() << "'" << refused << "' was read as a boolean";
    } catch (const ConfigError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find("'use_position_channel'"), std::string::npos) << message;
      EXPECT_NE(message.find("is not a boolean (allowed: true, True, TRUE, 1, false, False, FALSE, 0)"),
                std::string::npos)
          << message;
    }
  }
  EXPECT_EQ(BoolSpellings().size(), 8u);
}

TEST(ConfigTable, NullIsForNullableKeysOnly) {
  for (const char* null : {"null", "~", "None", ""}) {
    EnvConfig config;
    config.fixed_step_size = 0.5;
    SetConfigValue(config, "fixed_step_size", null);
    EXPECT_FALSE(config.fixed_step_size.has_value()) << null;
  }
  EnvConfig config;
  EXPECT_THROW(SetConfigValue(config, "ministep_size", "null"), ConfigError);
  const auto* ministep = FindField(EnvConfigFields(), "ministep_size");
  ASSERT_NE(ministep, nullptr);
  try {
    SetField(*ministep, config, std::monostate{});
    FAIL() << "null ministep_size accepted";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("needs a value of type double"), std::string::npos) << error.what();
  }
}

// Typed values (the wire's, JSON's) are checked as text is: no NaN, infinity or subnormal
// sneaks past the parser by arriving already parsed.
TEST(ConfigTable, TypedValuesAreCheckedAsTextIs) {
  const auto& penalty = *FindField(EnvConfigFields(), "collision_penalty");
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), 1e-310}) {
    EnvConfig config;
    EXPECT_THROW(SetField(penalty, config, bad), ConfigError) << bad;
  }
  EnvConfig config;
  EXPECT_THROW(SetField(penalty, config, std::string("0.25")), ConfigError) << "a string for a double";
  const auto& obstacles = *FindField(EnvConfigFields(), "obstacle_config");
  try {
    SetField(obstacles, config, std::string("spiral"));
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("'spiral' (allowed: small_empty, small_columns"), std::string::npos)
        << error.what();
  }
}

TEST(ConfigTable, JsonIsStrictlyTyped) {
  auto error_of = [](const char* key, const char* json) {
    const auto& field = *FindField(EnvConfigFields(), key);
    try {
      ValueFromJson(field.spec, nlohmann::json::parse(json));
    } catch (const ConfigError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("use_position_channel", "1").find("is not a boolean"), std::string::npos);
  EXPECT_NE(error_of("use_position_channel", "\"true\"").find("is not a boolean"), std::string::npos);
  EXPECT_NE(error_of("num_cubes", "3.5").find("is not an integer in [-2147483648, 2147483647]"), std::string::npos);
  EXPECT_NE(error_of("num_cubes", "2147483648").find("'2147483648'"), std::string::npos);
  EXPECT_NE(error_of("random_seed", "-1").find("is not an integer in [0, 18446744073709551615]"), std::string::npos);
  EXPECT_NE(error_of("room_length", "\"1.0\"").find("is not a number"), std::string::npos);
  EXPECT_NE(error_of("room_length", "null").find("needs a value"), std::string::npos);
  EXPECT_EQ(error_of("num_cubes", "10.0"), "") << "an integral float is an integer, as in text";
  const auto& seed = *FindField(EnvConfigFields(), "random_seed");
  EXPECT_EQ(ValueFromJson(seed.spec, nlohmann::json::parse("18446744073709551615")),
            ConfigValue(std::numeric_limits<std::uint64_t>::max()));
}

}  // namespace
}  // namespace sam::sim
