// Everything one training or evaluation run needs: the learner's keys (named as the authors'
// experiment YAML files name them, plus a few of ours) and the environment's keys (owned by
// sam::sim). Loaded from YAML, overridden by --set, validated, written back out.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "server/sim/config.h"

namespace sam::learner {

// A bad key, type or value. The message names the key, where it came from (file and line, or
// the --set flag) and what is accepted.
class LearnerConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class PolicyType { kDenseActionSpace, kSteeringCommands };
std::string_view PolicyTypeName(PolicyType type);  // "dense_action_space" | "steering_commands"

struct LearnerConfig {
  // --- The authors' learner keys -------------------------------------------------------------
  std::string experiment_name = "small_empty";
  PolicyType policy_type = PolicyType::kDenseActionSpace;
  int num_input_channels = 4;
  int batch_size = 32;
  double discount_factor = 0.99;
  int exploration_timesteps = 6000;
  double final_exploration = 0.01;
  std::optional<double> grad_norm_clipping = 10.0;
  double learning_rate = 0.01;
  double weight_decay = 1e-4;
  int learning_starts = 1000;
  int replay_buffer_size = 10000;
  int target_update_freq = 1000;
  int total_timesteps = 60000;
  int checkpoint_freq = 1000;
  bool use_double_dqn = true;
  // Directory bookkeeping of the authors' scripts; accepted and written back, --out wins.
  std::optional<std::string> log_dir;
  std::optional<std::string> checkpoint_dir;
  std::optional<std::string> checkpoint_path;
  std::optional<std::string> model_path;
  std::optional<std::string> run_name;
  std::string logs_dir = "logs";
  std::string checkpoints_dir = "checkpoints";

  // --- Ours -----------------------------------------------------------------------------------
  std::string network = "paper";             // "paper" (ResNet-18 widths), "small" or "unet" (CPU-sized)
  std::string optimizer = "sgd";             // "sgd" (the paper's), "adam" or "adamw"
  std::string memory_format = "contiguous";  // "contiguous" (the authors') or "channels_last"
  double momentum = 0.9;
  int updates_per_transition = 1;        // gradient steps per stored transition once learning
  std::uint64_t seed = 0;                // network init, exploration, replay sampling, episode seeds
  int visualization_freq_episodes = 10;  // Q-map picture to TensorBoard every N episodes
  int log_freq_steps = 100;              // per-100-step CSV row and TensorBoard scalars

  // --- The environment's keys (sam::sim::ConfigKeys()) ----------------------------------------
  sim::EnvConfig env;

  int total_timesteps_with_warm_up() const { return learning_starts + total_timesteps; }
};

// Keys this file owns (the learner's), sorted; the environment's come from sim::ConfigKeys().
// Both are tables of typed fields (sim::ConfigField): text, YAML and JSON go through them.
const std::vector<std::string>& LearnerKeys();
// Both lists, sorted: what a config file may contain.
std::vector<std::string> AcceptedKeys();
// The rows of both tables (the environment's reach LearnerConfig::env), sorted by key.
const std::vector<sim::ConfigField<LearnerConfig>>& LearnerConfigFields();

// Sets one key from its text form (YAML scalar or --set value). `origin` says where the value
// came from ("config/x.yml line 12", "--set") and is put in every error message.
void SetKey(LearnerConfig& config, std::string_view key, std::string_view value, std::string_view origin);

// Reads an experiment file in the authors' format on top of `config`.
void ApplyYamlFile(LearnerConfig& config, const std::string& path);
// Applies "key=value" overrides in order.
void ApplyOverrides(LearnerConfig& config, const std::vector<std::string>& key_equals_value);

// Throws LearnerConfigError naming the first impossible value (environment ones included).
void Validate(const LearnerConfig& config);

// Every key with its text form (sim::FormatValueText), learner's and environment's, sorted by key.
std::vector<std::pair<std::string, std::string>> ToKeyValues(const LearnerConfig& config);
std::string ToYaml(const LearnerConfig& config);
std::string ToJson(const LearnerConfig& config);  // numbers, booleans and nulls typed
// Reads a JSON object of keys (ToJson's form) on top of `config`; `origin` names the source in
// every error. Values are strictly typed: a boolean key takes true or false, not 1 or "true".
void ApplyJson(LearnerConfig& config, const std::string& json_text, std::string_view origin);

// Default config for a preset environment ("SmallEmpty", ...): the paper's settings.
LearnerConfig PresetLearnerConfig(std::string_view env_name);

}  // namespace sam::learner
