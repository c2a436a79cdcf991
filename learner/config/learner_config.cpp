#include "learner/config/learner_config.h"

#include "server/sim/text_values.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "server/sim/state.h"

namespace sam::learner {
namespace {

using sim::FormatDoubleText;

std::string Join(const std::vector<std::string>& names) { return sim::JoinNames(names); }
std::string FormatDouble(double value) { return FormatDoubleText(value); }

const std::vector<sim::ConfigField<LearnerConfig>>& LearnerFields() {
  using C = LearnerConfig;
  using sim::MemberField;
  static const std::vector<sim::ConfigField<LearnerConfig>> table = [] {
    std::vector<sim::ConfigField<LearnerConfig>> fields = {
        MemberField("experiment_name", &C::experiment_name, "the run's name in the authors' files"),
        sim::EnumField("policy_type", &C::policy_type, "the action space the policy chooses in",
                       {{"dense_action_space", PolicyType::kDenseActionSpace},
                        {"steering_commands", PolicyType::kSteeringCommands}}),
        MemberField("num_input_channels", &C::num_input_channels, "state channels; must match the environment's"),
        MemberField("batch_size", &C::batch_size, "transitions per gradient step"),
        MemberField("discount_factor", &C::discount_factor, "in (0, 1]"),
        MemberField("exploration_timesteps", &C::exploration_timesteps, "steps over which epsilon decays"),
        MemberField("final_exploration", &C::final_exploration, "epsilon after the decay, in [0, 1]"),
        MemberField("grad_norm_clipping", &C::grad_norm_clipping, "gradient norm limit; null = none"),
        MemberField("learning_rate", &C::learning_rate, "SGD step size"),
        MemberField("weight_decay", &C::weight_decay, "L2 weight decay"),
        MemberField("learning_starts", &C::learning_starts, "random warm-up transitions before learning"),
        MemberField("replay_buffer_size", &C::replay_buffer_size, "transitions kept"),
        MemberField("target_update_freq", &C::target_update_freq, "steps between target network copies"),
        MemberField("total_timesteps", &C::total_timesteps, "learning steps after the warm-up"),
        MemberField("checkpoint_freq", &C::checkpoint_freq, "steps between checkpoints"),
        MemberField("use_double_dqn", &C::use_double_dqn, "double DQN targets"),
        MemberField("log_dir", &C::log_dir, "the authors' bookkeeping; --out wins"),
        MemberField("checkpoint_dir", &C::checkpoint_dir, "the authors' bookkeeping; --out wins"),
        MemberField("checkpoint_path", &C::checkpoint_path, "the authors' bookkeeping; --out wins"),
        MemberField("model_path", &C::model_path, "the authors' bookkeeping; --out wins"),
        MemberField("run_name", &C::run_name, "the authors' bookkeeping; --out wins"),
        MemberField("logs_dir", &C::logs_dir, "the authors' bookkeeping; --out wins"),
        MemberField("checkpoints_dir", &C::checkpoints_dir, "the authors' bookkeeping; --out wins"),
        MemberField("network", &C::network,
                    "paper (ResNet-18 widths), small (its topology, CPU-sized) or unet (an encoder-decoder for CPUs)",
                    {"paper", "small", "unet"}),
        MemberField("optimizer", &C::optimizer,
                    "sgd (the paper's, with momentum), adam (weight_decay as L2 in the gradient) or adamw "
                    "(weight_decay decoupled); all take learning_rate and weight_decay",
                    {"sgd", "adam", "adamw"}),
        MemberField("memory_format", &C::memory_format,
                    "contiguous (the authors') or channels_last (faster convolutions on CPUs, same values to "
                    "float rounding)",
                    {"contiguous", "channels_last"}),
        MemberField("momentum", &C::momentum, "SGD momentum"),
        MemberField("updates_per_transition", &C::updates_per_transition,
                    "gradient steps per stored transition once learning"),
        MemberField("seed", &C::seed, "network init, exploration, replay sampling, episode seeds"),
        MemberField("visualization_freq_episodes", &C::visualization_freq_episodes,
                    "Q-map picture to TensorBoard every N episodes"),
        MemberField("log_freq_steps", &C::log_freq_steps, "steps per CSV row and TensorBoard scalars"),
    };
    std::sort(fields.begin(), fields.end(), [](const auto& a, const auto& b) { return a.spec.name < b.spec.name; });
    return fields;
  }();
  return table;
}

// The environment's keys, stored in LearnerConfig::env: the same rows, reached through `env`.
const std::vector<sim::ConfigField<LearnerConfig>>& EnvFields() {
  static const std::vector<sim::ConfigField<LearnerConfig>> table = [] {
    std::vector<sim::ConfigField<LearnerConfig>> fields;
    for (const auto& env_field : sim::EnvConfigFields()) {
      fields.push_back(sim::ConfigField<LearnerConfig>{
          env_field.spec, [get = env_field.get](const LearnerConfig& c) { return get(c.env); },
          [store = env_field.store](LearnerConfig& c, const sim::ConfigValue& v) { store(c.env, v); }});
    }
    return fields;
  }();
  return table;
}

}  // namespace

const std::vector<sim::ConfigField<LearnerConfig>>& LearnerConfigFields() {
  static const std::vector<sim::ConfigField<LearnerConfig>> table = [] {
    std::vector<sim::ConfigField<LearnerConfig>> fields = LearnerFields();
    fields.insert(fields.end(), EnvFields().begin(), EnvFields().end());
    std::sort(fields.begin(), fields.end(), [](const auto& a, const auto& b) { return a.spec.name < b.spec.name; });
    return fields;
  }();
  return table;
}

namespace {

const sim::ConfigField<LearnerConfig>& FindKey(std::string_view key, std::string_view origin) {
  if (const auto* field = sim::FindField(LearnerConfigFields(), key)) return *field;
  throw LearnerConfigError("unknown config key '" + sim::ExcerptForMessage(key) + "' (" + std::string(origin) + ")" +
                           sim::DidYouMean(key, AcceptedKeys()) + "; accepted keys: " + Join(AcceptedKeys()));
}

// A value error with where it came from ("config/x.yml line 12", "--set ...") appended.
[[noreturn]] void Rethrow(const sim::ConfigError& error, std::string_view origin) {
  throw LearnerConfigError(std::string(error.what()) + " (" + std::string(origin) + ")");
}

std::string Where(const std::string& path, const YAML::Mark& mark) {
  return path + " line " + std::to_string(mark.line + 1);
}

void RequirePositive(std::string_view key, double value) {
  if (!(value > 0))
    throw LearnerConfigError("config key '" + std::string(key) + "' must be > 0, got " + FormatDouble(value));
}
void RequireNonNegative(std::string_view key, double value) {
  if (!(value >= 0))
    throw LearnerConfigError("config key '" + std::string(key) + "' must be >= 0, got " + FormatDouble(value));
}

}  // namespace

std::string_view PolicyTypeName(PolicyType type) {
  return type == PolicyType::kSteeringCommands ? "steering_commands" : "dense_action_space";
}

const std::vector<std::string>& LearnerKeys() {
  static const std::vector<std::string> keys = sim::FieldNames(LearnerFields());
  return keys;
}

std::vector<std::string> AcceptedKeys() { return sim::FieldNames(LearnerConfigFields()); }

void SetKey(LearnerConfig& config, std::string_view key, std::string_view value, std::string_view origin) {
  const auto& field = FindKey(key, origin);
  try {
    sim::SetFieldFromText(field, config, value);
  } catch (const sim::ConfigError& error) {
    Rethrow(error, origin);
  }
}

void ApplyYamlFile(LearnerConfig& config, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw LearnerConfigError("cannot read config file '" + path + "'");
  } catch (const YAML::Exception& error) {
    throw LearnerConfigError("config file '" + path + "' is not valid YAML: " + error.what());
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) {
    throw LearnerConfigError("config file '" + path + "' must be a mapping of key: value (" + Where(path, root.Mark()) +
                             ")");
  }
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    const YAML::Node& value = entry.second;
    const std::string origin = Where(path, entry.first.Mark());
    if (value.IsNull()) {
      SetKey(config, key, "null", origin);
    } else if (value.IsScalar()) {
      SetKey(config, key, value.Scalar(), origin);
    } else {
      throw LearnerConfigError("config key '" + key + "' (" + origin + "): expected a single value, got a " +
                               (value.IsMap() ? "mapping" : "list"));
    }
  }
}

void ApplyOverrides(LearnerConfig& config, const std::vector<std::string>& key_equals_value) {
  for (const auto& item : key_equals_value) {
    const std::optional<sim::KeyValueText> split = sim::SplitKeyValueText(item);
    if (!split) throw LearnerConfigError("--set '" + item + "': expected key=value");
    SetKey(config, split->key, split->value, "--set " + item);
  }
}

void Validate(const LearnerConfig& config) {
  try {
    sim::ValidateConfig(config.env);
  } catch (const sim::ConfigError& error) {
    throw LearnerConfigError(error.what());
  }
  RequirePositive("batch_size", config.batch_size);
  RequirePositive("num_input_channels", config.num_input_channels);
  if (!(config.discount_factor > 0 && config.discount_factor <= 1)) {
    throw LearnerConfigError("config key 'discount_factor' must be in (0, 1], got " +
                             FormatDouble(config.discount_factor));
  }
  RequireNonNegative("exploration_timesteps", config.exploration_timesteps);
  if (!(config.final_exploration >= 0 && config.final_exploration <= 1)) {
    throw LearnerConfigError("config key 'final_exploration' must be in [0, 1], got " +
                             FormatDouble(config.final_exploration));
  }
  if (config.grad_norm_clipping) RequirePositive("grad_norm_clipping", *config.grad_norm_clipping);
  RequirePositive("learning_rate", config.learning_rate);
  RequireNonNegative("weight_decay", config.weight_decay);
  RequireNonNegative("momentum", config.momentum);
  RequireNonNegative("learning_starts", config.learning_starts);
  RequirePositive("replay_buffer_size", config.replay_buffer_size);
  RequirePositive("target_update_freq", config.target_update_freq);
  RequireNonNegative("total_timesteps", config.total_timesteps);
  RequirePositive("checkpoint_freq", config.checkpoint_freq);
  RequireNonNegative("updates_per_transition", config.updates_per_transition);
  RequirePositive("visualization_freq_episodes", config.visualization_freq_episodes);
  RequirePositive("log_freq_steps", config.log_freq_steps);
  if (config.batch_size > config.replay_buffer_size) {
    throw LearnerConfigError("config key 'batch_size' (" + std::to_string(config.batch_size) +
                             ") must be <= replay_buffer_size (" + std::to_string(config.replay_buffer_size) + ")");
  }
  const bool steering = config.policy_type == PolicyType::kSteeringCommands;
  if (steering != config.env.use_steering_commands) {
    throw LearnerConfigError("config key 'policy_type' is '" + std::string(PolicyTypeName(config.policy_type)) +
                             "' but use_steering_commands is " + (config.env.use_steering_commands ? "true" : "false") +
                             " (steering_commands goes with use_steering_commands: true)");
  }
  const std::vector<std::string> channels = sim::ChannelNames(config.env);
  if (config.num_input_channels != static_cast<int>(channels.size())) {
    throw LearnerConfigError("config key 'num_input_channels' is " + std::to_string(config.num_input_channels) +
                             " but the environment's channel keys give " + std::to_string(channels.size()) +
                             " channels (" + Join(channels) + ")");
  }
}

std::vector<std::pair<std::string, std::string>> ToKeyValues(const LearnerConfig& config) {
  std::vector<std::pair<std::string, std::string>> values;
  for (const auto& field : LearnerConfigFields()) values.emplace_back(field.spec.name, sim::FieldText(field, config));
  return values;
}

std::string ToYaml(const LearnerConfig& config) {
  // One "key: value" line per key, sorted, as the authors' files are written. Numbers,
  // booleans and null are plain scalars in the shortest text that reads back the same value.
  std::string yaml;
  for (const auto& field : LearnerConfigFields()) {
    const sim::ConfigValue value = field.get(config);
    std::string text = sim::FormatValueText(value);
    if (const auto* string = std::get_if<std::string>(&value)) {
      YAML::Emitter scalar;
      scalar << *string;
      text = scalar.c_str();
    }
    yaml += field.spec.name + ": " + text + "\n";
  }
  return yaml;
}

std::string ToJson(const LearnerConfig& config) {
  nlohmann::json json = nlohmann::json::object();
  for (const auto& field : LearnerConfigFields()) json[field.spec.name] = sim::ValueToJson(field.get(config));
  return json.dump(2);
}

void ApplyJson(LearnerConfig& config, const std::string& json_text, std::string_view origin) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& error) {
    throw LearnerConfigError(std::string(origin) + " is not valid JSON: " + error.what());
  }
  if (!json.is_object()) throw LearnerConfigError(std::string(origin) + " must be a JSON object of key: value");
  for (const auto& [key, value] : json.items()) {
    const auto& field = FindKey(key, origin);
    try {
      sim::SetField(field, config, sim::ValueFromJson(field.spec, value));
    } catch (const sim::ConfigError& error) {
      Rethrow(error, origin);
    }
  }
}

LearnerConfig PresetLearnerConfig(std::string_view env_name) {
  LearnerConfig config;
  try {
    config.env = sim::PresetConfig(env_name);
  } catch (const sim::ConfigError& error) {
    throw LearnerConfigError(error.what());
  }
  config.experiment_name = std::string(sim::ObstacleConfigName(config.env.obstacle_config));
  return config;
}

}  // namespace sam::learner
