// Experiment files in the authors' format, --set overrides, and the error messages.
#include "learner/config/learner_config.h"
#include "learner/config/config_loading.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(LearnerConfig, ReadsAnAuthorsFile) {
  LearnerConfig config;
  ApplyYamlFile(config, std::string(SAM_SOURCE_DIR) +
                            "/config/experiments/steering-commands/small_empty-steering_commands.yml");
  EXPECT_EQ(config.policy_type, PolicyType::kSteeringCommands);
  EXPECT_EQ(config.num_input_channels, 6);
  EXPECT_EQ(config.env.steering_commands_num_turns, 18);
  EXPECT_TRUE(config.env.use_steering_commands);
  EXPECT_EQ(config.env.fixed_step_size, 0.25);
  EXPECT_EQ(config.total_timesteps, 60000);
  EXPECT_EQ(config.grad_norm_clipping, 10.0);
  EXPECT_FALSE(config.log_dir.has_value());
  EXPECT_NO_THROW(Validate(config));
}

TEST(LearnerConfig, UnknownKeyNamesKeyFileLineAndAcceptedKeys) {
  const std::string path = WriteTemp("sam_bad_key.yml", "batch_size: 32\nbatch_sise: 16\n");
  LearnerConfig config;
  try {
    ApplyYamlFile(config, path);
    FAIL() << "no error";
  } catch (const LearnerConfigError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("'batch_sise'"), std::string::npos) << message;
    EXPECT_NE(message.find(path + " line 2"), std::string::npos) << message;
    EXPECT_NE(message.find("accepted keys"), std::string::npos) << message;
    EXPECT_NE(message.find("target_update_freq"), std::string::npos) << message;
    EXPECT_NE(message.find("use_shortest_path_channel"), std::string::npos) << message;
  }
}

TEST(LearnerConfig, WrongTypesNameKeyAndLine) {
  struct Case {
    std::string text;
    std::string key;
  };
  for (const Case& c : {Case{"learning_rate: fast\n", "learning_rate"}, Case{"\n\nbatch_size: 3.5\n", "batch_size"},
                        Case{"use_double_dqn: maybe\n", "use_double_dqn"}, Case{"num_cubes: ten\n", "num_cubes"},
                        Case{"policy_type: greedy\n", "policy_type"}, Case{"batch_size: [1, 2]\n", "batch_size"}}) {
    const std::string path = WriteTemp("sam_bad_type.yml", c.text);
    LearnerConfig config;
    try {
      ApplyYamlFile(config, path);
      FAIL() << c.text;
    } catch (const LearnerConfigError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find("'" + c.key + "'"), std::string::npos) << message;
      EXPECT_NE(message.find(" line "), std::string::npos) << message;
    }
  }
}

TEST(LearnerConfig, OverridesAndValidation) {
  ConfigSources sources;
  sources.env_name = "LargeColumns";
  sources.overrides = {"network=small", "total_timesteps=300", "fixed_step_size=null"};
  const LearnerConfig config = LoadConfig(sources);
  EXPECT_EQ(config.network, "small");
  EXPECT_EQ(config.total_timesteps, 300);
  EXPECT_EQ(config.env.num_cubes, 20);
  EXPECT_EQ(config.experiment_name, "large_columns");

  sources.overrides = {"network=huge"};
  EXPECT_THROW(LoadConfig(sources), LearnerConfigError);
  sources.overrides = {"network=unet", "optimizer=adam"};
  EXPECT_EQ(LoadConfig(sources).optimizer, "adam");
  EXPECT_EQ(LoadConfig(sources).network, "unet");
  sources.overrides = {"optimizer=rmsprop"};
  try {
    LoadConfig(sources);
    FAIL() << "optimizer=rmsprop was accepted";
  } catch (const LearnerConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("(allowed: sgd, adam, adamw)"), std::string::npos) << error.what();
  }
  sources.overrides = {"batch_size"};
  EXPECT_THROW(LoadConfig(sources), LearnerConfigError);
  // Channels must agree with the environment's channel keys.
  sources.overrides = {"use_position_channel=true"};
  try {
    LoadConfig(sources);
    FAIL();
  } catch (const LearnerConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("num_input_channels"), std::string::npos);
  }
  sources.overrides = {"policy_type=steering_commands"};
  EXPECT_THROW(LoadConfig(sources), LearnerConfigError);
}

TEST(LearnerConfig, YamlRoundTrip) {
  ConfigSources sources;
  sources.config_path = std::string(SAM_SOURCE_DIR) + "/config/experiments/base/large_divider.yml";
  sources.overrides = {"seed=7", "checkpoint_path=/tmp/x"};
  const LearnerConfig config = LoadConfig(sources);
  const std::string path = WriteTemp("sam_roundtrip.yml", ToYaml(config));
  ConfigSources again;
  again.config_path = path;
  const LearnerConfig reread = LoadConfig(again);
  EXPECT_EQ(ToKeyValues(reread), ToKeyValues(config));
  EXPECT_NE(ToJson(config).find("\"seed\": 7"), std::string::npos);
}

// Every shipped experiment file loads and validates; there is one per experiment of Tables
// I-IV for each of the four environments.
TEST(ShippedConfigs, AllLoadAndValidate) {
  int count = 0;
  for (const auto& entry : fs::recursive_directory_iterator(std::string(SAM_SOURCE_DIR) + "/config/experiments")) {
    if (entry.path().extension() != ".yml") continue;
    ConfigSources sources;
    sources.config_path = entry.path().string();
    EXPECT_NO_THROW(LoadConfig(sources)) << entry.path();
    ++count;
  }
  EXPECT_EQ(count, 40);
}

// The binary's --dry-run: exit 0 and the resolved config as JSON; a bad file exits 1.
TEST(ShippedConfigs, DryRunOfTheBinary) {
  const std::string binary = SAM_LEARNER_BINARY;
  const std::string good = binary + " --dry-run --config " + SAM_SOURCE_DIR +
                           "/config/experiments/base/small_columns.yml --set network=small > /dev/null";
  EXPECT_EQ(std::system(good.c_str()), 0);
  const std::string path = WriteTemp("sam_dry_bad.yml", "discount_factor: 2\n");
  const std::string bad = binary + " --dry-run --config " + path + " 2> /dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

}  // namespace
}  // namespace sam::learner
