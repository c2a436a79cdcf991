// A run's config through each of its forms (--set text, YAML files, JSON): every key, the
// learner's and the environment's, reads back bit-exactly, and the one value parser gives
// both kinds of key the same booleans.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>

#include "learner/config/learner_config.h"
#include "tests/server/sim/config_value_samples.h"

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

// A config where every key differs from its default and the doubles are ones a short decimal
// or float round trip gets wrong; `round` picks among the hard values so that each key meets
// several of them over the rounds, and strings YAML would misread unquoted.
LearnerConfig HardConfig(int round) {
  const std::vector<double> doubles = sim::testing::HardDoubles();
  // Not "null", "~", "None" or "": a nullable string key reads those texts as null.
  const std::vector<std::string> strings = {"a: b # c", "true", "'quoted' \"twice\"", "10", " spaced ", "[x]"};
  LearnerConfig config;
  int k = round;
  for (const auto& field : LearnerConfigFields()) {
    ++k;
    sim::ConfigValue value;
    switch (field.spec.type) {
      case sim::ValueType::kBool: value = !std::get<bool>(field.get(config)); break;
      case sim::ValueType::kInt32: value = std::numeric_limits<std::int32_t>::max() - k; break;
      case sim::ValueType::kUInt64: value = std::numeric_limits<std::uint64_t>::max() - k; break;
      case sim::ValueType::kDouble: value = doubles[k % doubles.size()]; break;
      case sim::ValueType::kString:
        value = field.spec.allowed.empty() ? strings[k % strings.size()] : field.spec.allowed.back();
        break;
    }
    sim::SetField(field, config, value);
  }
  return config;
}

// Every key's value, compared by alternative and bits (-0.0 is not 0.0).
void ExpectBitIdentical(const LearnerConfig& a, const LearnerConfig& b, const std::string& how) {
  for (const auto& field : LearnerConfigFields()) {
    EXPECT_TRUE(sim::testing::BitIdentical(field.get(a), field.get(b)))
        << how << ": " << field.spec.name << " " << sim::FieldText(field, a) << " vs " << sim::FieldText(field, b);
  }
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(LearnerConfigFormats, EveryKeyRoundTripsThroughTextYamlAndJsonBitExactly) {
  for (int round = 0; round < 7; ++round) {
    const LearnerConfig config = HardConfig(round);

    LearnerConfig from_text;
    std::vector<std::string> overrides;
    for (const auto& [key, text] : ToKeyValues(config)) overrides.push_back(key + "=" + text);
    ApplyOverrides(from_text, overrides);
    ExpectBitIdentical(from_text, config, "--set round " + std::to_string(round));

    LearnerConfig from_yaml;
    ApplyYamlFile(from_yaml, WriteTemp("sam_formats_" + std::to_string(round) + ".yml", ToYaml(config)));
    ExpectBitIdentical(from_yaml, config, "YAML round " + std::to_string(round));

    LearnerConfig from_json;
    ApplyJson(from_json, ToJson(config), "round " + std::to_string(round));
    ExpectBitIdentical(from_json, config, "JSON round " + std::to_string(round));
  }
}

TEST(LearnerConfigFormats, EveryKeyIsInTheTableOnceWithADocLine) {
  const std::vector<std::string> keys = AcceptedKeys();
  EXPECT_EQ(keys.size(), LearnerKeys().size() + sim::ConfigKeys().size());
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
  EXPECT_EQ(std::adjacent_find(keys.begin(), keys.end()), keys.end()) << "a key in both tables";
  for (const auto& field : LearnerConfigFields()) EXPECT_FALSE(field.spec.doc.empty()) << field.spec.name;
}

TEST(LearnerConfigFormats, NullableKeysRoundTripTheirNull) {
  LearnerConfig config;  // the bookkeeping paths and random_seed are null by default
  config.grad_norm_clipping.reset();
  ASSERT_FALSE(config.model_path.has_value());
  ASSERT_FALSE(config.env.random_seed.has_value());
  LearnerConfig from_yaml;
  ApplyOverrides(from_yaml, {"grad_norm_clipping=3", "model_path=x", "random_seed=4"});
  ApplyYamlFile(from_yaml, WriteTemp("sam_formats_null.yml", ToYaml(config)));
  ExpectBitIdentical(from_yaml, config, "YAML nulls");
  LearnerConfig from_json = from_yaml;
  from_json.grad_norm_clipping = 3.0;
  ApplyJson(from_json, ToJson(config), "nulls");
  ExpectBitIdentical(from_json, config, "JSON nulls");
  EXPECT_NE(ToJson(config).find("\"grad_norm_clipping\": null"), std::string::npos);
}

TEST(LearnerConfigFormats, LearnerAndEnvironmentKeysReadBooleansAlike) {
  LearnerConfig config;
  ApplyOverrides(config, {"use_double_dqn=0", "use_position_channel=1"});
  EXPECT_FALSE(config.use_double_dqn);
  EXPECT_TRUE(config.env.use_position_channel);
  ApplyOverrides(config, {"use_double_dqn=TRUE", "use_position_channel=False"});
  EXPECT_TRUE(config.use_double_dqn);
  EXPECT_FALSE(config.env.use_position_channel);
  for (const char* key : {"use_double_dqn", "use_position_channel"}) {
    try {
      ApplyOverrides(config, {std::string(key) + "=yes"});
      ADD_FAILURE() << key << "=yes accepted";
    } catch (const LearnerConfigError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find("config key '" + std::string(key) + "': 'yes' is not a boolean (allowed: true"),
                std::string::npos)
          << message;
      EXPECT_NE(message.find("(--set " + std::string(key) + "=yes)"), std::string::npos) << message;
    }
  }
}

TEST(LearnerConfigFormats, JsonErrorsNameTheKeyAndTheSource) {
  LearnerConfig config;
  auto message_of = [&](const std::string& json) {
    try {
      ApplyJson(config, json, "run/config.json");
    } catch (const LearnerConfigError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_NE(message_of("{\"use_double_dqn\": 1}").find("'use_double_dqn'"), std::string::npos);
  EXPECT_NE(message_of("{\"use_double_dqn\": 1}").find("run/config.json"), std::string::npos);
  EXPECT_NE(message_of("{\"batch_sise\": 3}").find("did you mean 'batch_size'"), std::string::npos);
  EXPECT_NE(message_of("{\"network\": \"huge\"}").find("(allowed: paper, small, unet)"), std::string::npos);
  EXPECT_NE(message_of("[1, 2]").find("must be a JSON object"), std::string::npos);
  EXPECT_NE(message_of("{").find("is not valid JSON"), std::string::npos);
  EXPECT_EQ(message_of("{\"batch_size\": 64, \"fixed_step_size\": 0.25}"), "");
  EXPECT_EQ(config.batch_size, 64);
  EXPECT_EQ(config.env.fixed_step_size, 0.25);
}

// The channel count a config must declare is the number of channels the environment names.
TEST(LearnerConfigFormats, ChannelCountComesFromTheChannelNames) {
  LearnerConfig config = PresetLearnerConfig("SmallEmpty");
  config.env.use_position_channel = true;
  try {
    Validate(config);
    FAIL() << "4 channels accepted for 6";
  } catch (const LearnerConfigError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("give 6 channels (overhead_map, robot, shortest_path_from_robot, "
                           "shortest_path_to_receptacle, position_x, position_y)"),
              std::string::npos)
        << message;
  }
  config.num_input_channels = 6;
  EXPECT_NO_THROW(Validate(config));
}

}  // namespace
}  // namespace sam::learner
