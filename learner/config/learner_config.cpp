#include "learner/config/learner_config.h"

#include "server/sim/text_values.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

namespace sam::learner {
namespace {

using sim::FormatDoubleText;
using sim::IsNullText;

std::string Join(const std::vector<std::string>& names) { return sim::JoinNames(names); }
std::string FormatDouble(double value) { return FormatDoubleText(value); }

[[noreturn]] void Fail(std::string_view key, std::string_view value, std::string_view origin, std::string_view why) {
  throw LearnerConfigError("config key '" + std::string(key) + "' (" + std::string(origin) + "): '" +
                           std::string(value) + "' " + std::string(why));
}

bool ParseBool(std::string_view key, std::string_view text, std::string_view origin) {
  if (auto value = sim::ParseBoolText(text)) return *value;
  Fail(key, text, origin, "is not a boolean (expected true or false)");
}

double ParseDouble(std::string_view key, std::string_view text, std::string_view origin) {
  if (auto value = sim::ParseFiniteText(text)) return *value;
  Fail(key, text, origin, "is not a finite number");
}

template <typename Int>
Int ParseInteger(std::string_view key, std::string_view text, std::string_view origin) {
  if (auto value = sim::ParseIntegerText<Int>(text)) return *value;
  Fail(key, text, origin, "is not an integer");
}

struct LearnerKey {
  std::function<void(LearnerConfig&, std::string_view value, std::string_view origin)> set;
  std::function<std::string(const LearnerConfig&)> get;
  enum class Kind { kBool, kNumber, kString, kNullableNumber, kNullableString } kind;
};

using Kind = LearnerKey::Kind;

#define SAM_INT(field)                                                                                   \
  {#field, LearnerKey{[](LearnerConfig& c, std::string_view v, std::string_view o) {                     \
                        c.field = ParseInteger<decltype(c.field)>(#field, v, o);                         \
                      },                                                                                 \
                      [](const LearnerConfig& c) { return std::to_string(c.field); }, Kind::kNumber}}
#define SAM_DOUBLE(field)                                                                                \
  {#field, LearnerKey{[](LearnerConfig& c, std::string_view v, std::string_view o) {                     \
                        c.field = ParseDouble(#field, v, o);                                             \
                      },                                                                                 \
                      [](const LearnerConfig& c) { return FormatDouble(c.field); }, Kind::kNumber}}
#define SAM_BOOL(field)                                                                                  \
  {#field, LearnerKey{[](LearnerConfig& c, std::string_view v, std::string_view o) {                     \
                        c.field = ParseBool(#field, v, o);                                               \
                      },                                                                                 \
                      [](const LearnerConfig& c) { return std::string(c.field ? "true" : "false"); },    \
                      Kind::kBool}}
#define SAM_STRING(field)                                                                                \
  {#field, LearnerKey{[](LearnerConfig& c, std::string_view v, std::string_view) { c.field = std::string(v); }, \
                      [](const LearnerConfig& c) { return c.field; }, Kind::kString}}
#define SAM_NULLABLE_STRING(field)                                                                       \
  {#field, LearnerKey{[](LearnerConfig& c, std::string_view v, std::string_view) {                       \
                        if (IsNullText(v)) c.field.reset(); else c.field = std::string(v);               \
                      },                                                                                 \
                      [](const LearnerConfig& c) { return c.field ? *c.field : std::string("null"); },   \
                      Kind::kNullableString}}

const std::map<std::string, LearnerKey, std::less<>>& LearnerKeyTable() {
  static const std::map<std::string, LearnerKey, std::less<>> table = {
      SAM_STRING(experiment_name),
      {"policy_type",
       LearnerKey{[](LearnerConfig& c, std::string_view v, std::string_view o) {
                    if (v == "dense_action_space") c.policy_type = PolicyType::kDenseActionSpace;
                    else if (v == "steering_commands") c.policy_type = PolicyType::kSteeringCommands;
                    else Fail("policy_type", v, o, "is not a policy type (allowed: dense_action_space, steering_commands)");
                  },
                  [](const LearnerConfig& c) { return std::string(PolicyTypeName(c.policy_type)); }, Kind::kString}},
      SAM_INT(num_input_channels),
      SAM_INT(batch_size),
      SAM_DOUBLE(discount_factor),
      SAM_INT(exploration_timesteps),
      SAM_DOUBLE(final_exploration),
      {"grad_norm_clipping",
       LearnerKey{[](LearnerConfig& c, std::string_view v, std::string_view o) {
                    if (IsNullText(v)) c.grad_norm_clipping.reset();
                    else c.grad_norm_clipping = ParseDouble("grad_norm_clipping", v, o);
                  },
                  [](const LearnerConfig& c) {
                    return c.grad_norm_clipping ? FormatDouble(*c.grad_norm_clipping) : std::string("null");
                  },
                  Kind::kNullableNumber}},
      SAM_DOUBLE(learning_rate),
      SAM_DOUBLE(weight_decay),
      SAM_INT(learning_starts),
      SAM_INT(replay_buffer_size),
      SAM_INT(target_update_freq),
      SAM_INT(total_timesteps),
      SAM_INT(checkpoint_freq),
      SAM_BOOL(use_double_dqn),
      SAM_NULLABLE_STRING(log_dir),
      SAM_NULLABLE_STRING(checkpoint_dir),
      SAM_NULLABLE_STRING(checkpoint_path),
      SAM_NULLABLE_STRING(model_path),
      SAM_NULLABLE_STRING(run_name),
      SAM_STRING(logs_dir),
      SAM_STRING(checkpoints_dir),
      {"network",
       LearnerKey{[](LearnerConfig& c, std::string_view v, std::string_view o) {
                    if (v != "paper" && v != "small") Fail("network", v, o, "is not a network (allowed: paper, small)");
                    c.network = std::string(v);
                  },
                  [](const LearnerConfig& c) { return c.network; }, Kind::kString}},
      SAM_DOUBLE(momentum),
      SAM_INT(updates_per_transition),
      SAM_INT(seed),
      SAM_INT(visualization_freq_episodes),
      SAM_INT(log_freq_steps),
  };
  return table;
}

std::string Where(const std::string& path, const YAML::Mark& mark) {
  return path + " line " + std::to_string(mark.line + 1);
}

void RequirePositive(std::string_view key, double value) {
  if (!(value > 0)) throw LearnerConfigError("config key '" + std::string(key) + "' must be > 0, got " + FormatDouble(value));
}
void RequireNonNegative(std::string_view key, double value) {
  if (!(value >= 0)) throw LearnerConfigError("config key '" + std::string(key) + "' must be >= 0, got " + FormatDouble(value));
}

}  // namespace

std::string_view PolicyTypeName(PolicyType type) {
  return type == PolicyType::kSteeringCommands ? "steering_commands" : "dense_action_space";
}

const std::vector<std::string>& LearnerKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> names;
    for (const auto& [name, key] : LearnerKeyTable()) names.push_back(name);
    return names;
  }();
  return keys;
}

std::vector<std::string> AcceptedKeys() {
  std::vector<std::string> keys = LearnerKeys();
  for (const auto& key : sim::ConfigKeys()) keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  return keys;
}

void SetKey(LearnerConfig& config, std::string_view key, std::string_view value, std::string_view origin) {
  const auto& table = LearnerKeyTable();
  if (auto it = table.find(key); it != table.end()) {
    it->second.set(config, value, origin);
    return;
  }
  if (sim::IsConfigKey(key)) {
    try {
      sim::SetConfigValue(config.env, key, value);
    } catch (const sim::ConfigError& error) {
      throw LearnerConfigError(std::string(error.what()) + " (" + std::string(origin) + ")");
    }
    return;
  }
  throw LearnerConfigError("unknown config key '" + sim::ExcerptForMessage(key) + "' (" + std::string(origin) + ")" +
                           sim::DidYouMean(key, AcceptedKeys()) + "; accepted keys: " + Join(AcceptedKeys()));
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
    throw LearnerConfigError("config file '" + path + "' must be a mapping of key: value (" +
                             Where(path, root.Mark()) + ")");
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
    const auto equals = item.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw LearnerConfigError("--set '" + item + "': expected key=value");
    }
    SetKey(config, item.substr(0, equals), item.substr(equals + 1), "--set " + item);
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
    throw LearnerConfigError("config key 'discount_factor' must be in (0, 1], got " + FormatDouble(config.discount_factor));
  }
  RequireNonNegative("exploration_timesteps", config.exploration_timesteps);
  if (!(config.final_exploration >= 0 && config.final_exploration <= 1)) {
    throw LearnerConfigError("config key 'final_exploration' must be in [0, 1], got " + FormatDouble(config.final_exploration));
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
  const int expected_channels = 2 + (config.env.use_distance_to_receptacle_channel ? 1 : 0) +
                                (config.env.use_shortest_path_to_receptacle_channel ? 1 : 0) +
                                (config.env.use_shortest_path_channel ? 1 : 0) +
                                (config.env.use_position_channel ? 2 : 0);
  if (config.num_input_channels != expected_channels) {
    throw LearnerConfigError("config key 'num_input_channels' is " + std::to_string(config.num_input_channels) +
                             " but the environment's channel keys give " + std::to_string(expected_channels) +
                             " channels (overhead, robot, then one per use_*_channel key, two for use_position_channel)");
  }
}

std::vector<std::pair<std::string, std::string>> ToKeyValues(const LearnerConfig& config) {
  std::vector<std::pair<std::string, std::string>> values;
  for (const auto& [name, key] : LearnerKeyTable()) values.emplace_back(name, key.get(config));
  for (auto& kv : sim::ConfigToKeyValues(config.env)) values.push_back(std::move(kv));
  std::sort(values.begin(), values.end());
  return values;
}

namespace {

nlohmann::json TypedValue(std::string_view key, const std::string& text) {
  const auto& table = LearnerKeyTable();
  Kind kind = Kind::kString;
  if (auto it = table.find(key); it != table.end()) {
    kind = it->second.kind;
  } else {
    // Environment keys: infer from the text form sim::GetConfigValue writes.
    if (text == "true" || text == "false") return text == "true";
    if (text == "null") return nullptr;
    double number = 0.0;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), number);
    if (ec == std::errc() && ptr == text.data() + text.size()) {
      if (text.find_first_of(".eE") == std::string::npos) return std::stoll(text);
      return number;  // nlohmann::json prints the shortest text that reads back as this double
    }
    return text;
  }
  if (text == "null" && (kind == Kind::kNullableNumber || kind == Kind::kNullableString)) return nullptr;
  switch (kind) {
    case Kind::kBool: return text == "true";
    case Kind::kNumber:
    case Kind::kNullableNumber:
      if (text.find_first_of(".eE") == std::string::npos) return std::stoll(text);
      return std::stod(text);
    default: return text;
  }
}

}  // namespace

std::string ToYaml(const LearnerConfig& config) {
  // One "key: value" line per key, sorted, as the authors' files are written.
  std::string yaml;
  for (const auto& [key, text] : ToKeyValues(config)) {
    const nlohmann::json typed = TypedValue(key, text);
    std::string value;
    if (typed.is_string()) {
      YAML::Emitter scalar;
      scalar << text;
      value = scalar.c_str();
    } else {
      value = typed.dump();
    }
    yaml += key + ": " + value + "\n";
  }
  return yaml;
}

std::string ToJson(const LearnerConfig& config) {
  nlohmann::json json = nlohmann::json::object();
  for (const auto& [key, text] : ToKeyValues(config)) json[key] = TypedValue(key, text);
  return json.dump(2);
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
