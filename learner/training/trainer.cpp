#include "learner/training/trainer.h"

#include <unistd.h>

#include <chrono>
#include <deque>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <numeric>
#include <fstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "learner/training/checkpoint.h"
#include "learner/q_networks/dqn_agent.h"
#include "learner/config/epsilon_schedule.h"
#include "learner/outputs/metrics_log.h"
#include "learner/outputs/q_map_picture.h"
#include "learner/replay/replay_buffer.h"
#include "learner/outputs/tensorboard_writer.h"
#include "learner/replay/training_state.h"
#include "learner/vector_env/vector_env.h"
#include "server/files/atomic_file.h"

namespace sam::learner {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

DqnSettings MakeDqnSettings(const LearnerConfig& config, const sim::EnvSpec& spec, const std::string& device) {
  DqnSettings settings;
  const bool steering = config.policy_type == PolicyType::kSteeringCommands;
  settings.network = MakeNetworkShape(config.network, steering ? NetworkHead::kSteering : NetworkHead::kDenseActionMap,
                                      spec.channels, steering ? spec.num_actions : 1);
  settings.height = spec.height;
  settings.width = spec.width;
  settings.learning_rate = config.learning_rate;
  settings.momentum = config.momentum;
  settings.weight_decay = config.weight_decay;
  settings.discount_factor = config.discount_factor;
  settings.grad_norm_clipping = config.grad_norm_clipping;
  settings.use_double_dqn = config.use_double_dqn;
  settings.init_seed = config.seed;
  settings.device = device;
  return settings;
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = static_cast<long>(seconds);
  char text[32];
  std::snprintf(text, sizeof(text), "%ldh%02ldm%02lds", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

// Running means between two log rows.
struct Meter {
  double sum = 0.0;
  int count = 0;
  void Add(double v) { sum += v; ++count; }
  double Mean() const { return count ? sum / count : std::nan(""); }
  void Reset() { sum = 0.0; count = 0; }
};

constexpr const char* kEnvironmentsFile = "environments.json";

// What a run trains on, as <run>/environments.json keeps it (never the token itself).
std::string EnvironmentsToJson(const TrainerOptions& options) {
  nlohmann::json json;
  if (options.servers.empty()) {
    json["in_process_instances"] = options.num_envs;
  } else {
    json["servers"] = options.servers;
    json["envs_per_server"] = options.envs_per_server;
    json["token"] = !options.connection.token.empty();
    json["tls"] = options.connection.use_tls;
    json["tls_root_cert"] = options.connection.tls_root_cert_path;
    json["tls_server_name"] = options.connection.tls_server_name;
  }
  return json.dump(1) + "\n";
}

// On resume, unless told otherwise: the environments the run was started with, with the token
// and any TLS setting given now.
void UseRunEnvironments(const fs::path& file, TrainerOptions& options) {
  std::ifstream in(file);
  if (!in) {
    spdlog::warn("--resume: {} is missing; training on the environments given now", file.string());
    return;
  }
  try {
    const nlohmann::json json = nlohmann::json::parse(in);
    if (json.contains("in_process_instances")) {
      options.servers.clear();
      options.num_envs = json.at("in_process_instances");
      return;
    }
    options.servers = json.at("servers").get<std::vector<std::string>>();
    options.envs_per_server = json.at("envs_per_server");
    ServerConnection& connection = options.connection;
    connection.use_tls = connection.use_tls || json.at("tls").get<bool>();
    if (connection.tls_root_cert_path.empty()) connection.tls_root_cert_path = json.at("tls_root_cert");
    if (connection.tls_server_name.empty()) connection.tls_server_name = json.at("tls_server_name");
    if (json.at("token").get<bool>() && connection.token.empty()) {
      throw std::runtime_error("--resume: the run trained on servers that need a token (" + file.string() +
                               "); give it with --token-file or SAM_TOKEN");
    }
  } catch (const nlohmann::json::exception& error) {
    throw std::runtime_error("--resume: " + file.string() + " is malformed: " + error.what());
  }
}

class TrainingRun {
 public:
  explicit TrainingRun(const TrainerOptions& options) : options_(options), config_(options.config) {
    Validate(config_);
    out_ = fs::path(options.out_dir);
    if (options_.resume && !options_.override_environments) UseRunEnvironments(out_ / kEnvironmentsFile, options_);
    options_.connection.retry_seed = config_.seed;
    // The environments first: a server that cannot be reached leaves no empty run folder behind.
    env_ = options_.servers.empty()
               ? MakeInProcessVectorEnv(config_.env, options_.num_envs)
               : MakeRemoteVectorEnv(config_.env, options_.servers, options_.envs_per_server, options_.connection);
    fs::create_directories(options.out_dir);
    if (options_.resume) {
      spdlog::info("--resume: training on {}, {}", env_->Describe(),
                   options_.override_environments ? "as given now (not the environments the run was started with)"
                                                  : "the environments the run was started with");
    }
    const sim::EnvSpec& spec = env_->spec();
    if (spec.channels != config_.num_input_channels) {
      throw LearnerConfigError("config key 'num_input_channels' is " + std::to_string(config_.num_input_channels) +
                               " but the environment gives " + std::to_string(spec.channels) + " channels");
    }
    shape_ = {spec.channels, spec.height, spec.width};
    agent_ = std::make_unique<DqnAgent>(MakeDqnSettings(config_, spec, options.device));
    replay_ = std::make_unique<ReplayBuffer>(config_.replay_buffer_size, shape_, env_->size());
    config_yaml_ = ToYaml(config_);
    state_.action_rng.seed(config_.seed * 2 + 1);
    state_.replay_rng.seed(config_.seed * 2 + 2);
    state_.slots.resize(env_->size());
    transitions_per_slot_.assign(env_->size(), 0);
    if (options.resume) LoadCheckpointToResume();
    files::WriteFileAtomically((out_ / "config.yml").string(), config_yaml_);
    files::WriteFileAtomically((out_ / kEnvironmentsFile).string(), EnvironmentsToJson(options_));
    const std::int64_t keep = options.resume ? state_.timestep : -1;
    // One row per finished or lost episode, so the checkpoint's counts say how many to keep.
    episodes_csv_ = std::make_unique<CsvLog>((out_ / "episodes.csv").string(),
                                             std::vector<std::string>{"timestep", "episode", "cubes", "reward",
                                                                      "distance_m", "steps", "wall_s", "lost"},
                                             keep, options.resume ? state_.episodes + state_.lost_episodes : -1);
    steps_csv_ = std::make_unique<CsvLog>((out_ / "steps.csv").string(),
                                          std::vector<std::string>{"timestep", "episodes", "epsilon", "loss",
                                                                   "td_error", "q_min", "q_max", "grad_norm",
                                                                   "steps_per_s", "cubes_per_episode_recent"},
                                          keep);
    train_tb_ = std::make_unique<TensorBoardWriter>((out_ / "tensorboard" / "train").string());
    visual_tb_ = std::make_unique<TensorBoardWriter>((out_ / "tensorboard" / "visualization").string());
    if (options.resume) ReplayEpisodesInProgress();
    spdlog::info("run {}: {} on {}, network '{}' ({} parameters) on {}", out_.string(), config_.experiment_name,
                 env_->Describe(), config_.network, agent_->parameter_count(), agent_->device_name());
    spdlog::info("budget: {} random warm-up transitions (learning_starts) + {} learning transitions "
                 "(total_timesteps, as in the authors' files) = {} transitions in all",
                 config_.learning_starts, config_.total_timesteps, config_.total_timesteps_with_warm_up());
  }

  TrainerResult Go() {
    const auto start = Clock::now();
    last_log_time_ = start;
    last_log_timestep_ = state_.timestep;
    const std::int64_t total = config_.total_timesteps_with_warm_up();
    bool stop = state_.timestep >= total;
    bool interrupted = false;
    while (!stop) {
      if (options_.interrupt != nullptr && options_.interrupt->load()) {
        interrupted = true;
        break;
      }
      std::vector<SlotCommand> commands = ChooseCommands();
      std::vector<SlotOutcome> outcomes = env_->Run(commands);
      bool any_ok = false;
      for (std::size_t k = 0; k < outcomes.size() && !stop; ++k) {
        any_ok |= outcomes[k].ok;
        stop = Absorb(commands[k], std::move(outcomes[k]));
      }
      if (!any_ok) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      ShowProgress(false);
    }
    ShowProgress(true);
    if (options_.show_progress) std::fputc('\n', stderr);
    if (interrupted) {
      SaveCheckpoint((out_ / "checkpoints").string(), *agent_, *replay_, state_, config_yaml_);
      agent_->ExportPolicy((out_ / "policy.pt").string());
      spdlog::warn("interrupted at transition {} of {}; checkpoint saved in {} (policy.pt is the policy so far); "
                   "continue with: sam_learner --resume {}",
                   state_.timestep, total, (out_ / "checkpoints").string(), out_.string());
    }
    const bool finished = state_.timestep >= total;
    if (finished) {
      agent_->ExportPolicy((out_ / "policy.pt").string());
      files::WriteFileAtomically(out_ / "success", "\n");
    }
    train_tb_->Flush();
    visual_tb_->Flush();
    TrainerResult result;
    result.transitions = state_.timestep;
    result.episodes = state_.episodes;
    result.lost_episodes = state_.lost_episodes;
    result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    result.losses = losses_;
    result.transitions_per_slot = transitions_per_slot_;
    result.replay_bytes_per_transition = replay_->bytes_per_transition();
    result.replay_bytes = replay_->bytes_in_use();
    result.environments = env_->Describe();
    result.resumed_from = resumed_from_;
    result.total_transitions = total;
    result.interrupted = interrupted;
    for (const SlotState& slot : state_.slots) result.steps_in_progress += slot.needs_reset ? 0 : slot.episode_steps;
    spdlog::info("run {}: {} transitions, {} episodes in {}; replay {:.0f} bytes/transition ({:.1f} MB)",
                 out_.string(), result.transitions, result.episodes, FormatDuration(result.wall_s),
                 result.replay_bytes_per_transition, result.replay_bytes / 1e6);
    return result;
  }

 private:
  std::vector<SlotCommand> ChooseCommands() {
    std::vector<SlotCommand> commands;
    std::vector<int> greedy_slots;
    const double epsilon = Epsilon();
    const int num_actions = env_->spec().num_actions;
    for (int s = 0; s < env_->size(); ++s) {
      SlotState& slot = state_.slots[s];
      SlotCommand command;
      command.slot = s;
      if (slot.needs_reset) {
        command.kind = SlotCommand::Kind::kReset;
        slot.episode_seed = EpisodeSeed(config_.seed, s, slot.episodes_started);
        command.seed = slot.episode_seed;
      } else {
        command.kind = SlotCommand::Kind::kStep;
        if (std::uniform_real_distribution<double>(0.0, 1.0)(state_.action_rng) < epsilon) {
          command.action = std::uniform_int_distribution<int>(0, num_actions - 1)(state_.action_rng);
        } else {
          greedy_slots.push_back(static_cast<int>(commands.size()));
        }
      }
      commands.push_back(command);
    }
    if (!greedy_slots.empty()) {
      std::vector<float> states(greedy_slots.size() * shape_.floats());
      for (std::size_t g = 0; g < greedy_slots.size(); ++g) {
        replay_->DecodeFrame(state_.slots[commands[greedy_slots[g]].slot].current_frame, states.data() + g * shape_.floats());
      }
      const std::vector<float> q = agent_->QValues(states.data(), static_cast<int>(greedy_slots.size()));
      for (std::size_t g = 0; g < greedy_slots.size(); ++g) {
        commands[greedy_slots[g]].action = Argmax(q.data() + g * num_actions, num_actions);
      }
    }
    return commands;
  }

  double Epsilon() const {
    return ExplorationEpsilon(state_.timestep, config_.learning_starts, config_.exploration_timesteps,
                              config_.final_exploration);
  }

  // Returns true when the run should stop.
  bool Absorb(const SlotCommand& command, SlotOutcome outcome) {
    SlotState& slot = state_.slots[command.slot];
    if (!outcome.ok) {
      if (command.kind == SlotCommand::Kind::kStep) {
        ++state_.lost_episodes;
        spdlog::warn("slot {}: episode lost after {} steps ({})", command.slot, slot.episode_steps, outcome.error);
        ++slot.episodes_started;
        WriteEpisodeRow(slot, true);
      }
      replay_->ReleaseFrame(slot.current_frame);
      slot.current_frame = kNoFrame;
      slot.needs_reset = true;
      slot.episode_actions.clear();
      slot.episode_steps = 0;
      return false;
    }
    if (command.kind == SlotCommand::Kind::kReset) {
      replay_->ReleaseFrame(slot.current_frame);
      slot.current_frame = replay_->AddFrame(outcome.observation);
      slot.needs_reset = false;
      slot.episode_actions.clear();
      slot.episode_reward = 0.0;
      slot.episode_cubes = 0;
      slot.episode_distance_m = 0.0;
      slot.episode_steps = 0;
      return false;
    }
    const sim::StepInfo& info = outcome.info;
    const FrameId next = info.done ? kNoFrame : replay_->AddFrame(outcome.observation);
    Transition transition;
    transition.state = slot.current_frame;
    transition.action = command.action;
    transition.reward = static_cast<float>(info.reward);
    transition.ministeps = static_cast<float>(info.ministeps);
    transition.next_state = next;
    replay_->Push(transition);
    replay_->ReleaseFrame(slot.current_frame);
    slot.current_frame = next;
    slot.episode_actions.push_back(command.action);
    ++transitions_per_slot_[command.slot];
    slot.episode_reward += info.reward;
    slot.episode_cubes += info.cubes;
    slot.episode_distance_m += info.distance_m;
    ++slot.episode_steps;

    const std::int64_t t = state_.timestep;  // index of this transition (the authors' `timestep`)
    if (t >= config_.learning_starts && replay_->size() >= config_.batch_size) {
      for (int u = 0; u < config_.updates_per_transition; ++u) {
        replay_->Sample(config_.batch_size, state_.replay_rng, &batch_);
        const TrainStepStats stats = agent_->TrainStep(batch_);
        losses_.push_back(stats.loss);
        loss_.Add(stats.loss);
        td_error_.Add(stats.td_error_mean);
        q_min_.Add(stats.q_min);
        q_max_.Add(stats.q_max);
        grad_norm_.Add(stats.grad_norm);
        ++state_.train_steps;
      }
    }
    state_.timestep = t + 1;
    if (state_.timestep % config_.target_update_freq == 0) agent_->CopyOnlineToTarget();

    if (info.done) {
      ++state_.episodes;
      ++slot.episodes_started;
      slot.needs_reset = true;
      EndEpisode(slot);
    }
    if (state_.timestep % config_.log_freq_steps == 0) LogSteps();
    const std::int64_t total = config_.total_timesteps_with_warm_up();
    if (state_.timestep % config_.checkpoint_freq == 0 || state_.timestep == total) {
      SaveCheckpoint((out_ / "checkpoints").string(), *agent_, *replay_, state_, config_yaml_);
      agent_->ExportPolicy((out_ / "policy.pt").string());
    }
    return state_.timestep >= total ||
           (options_.stop_after_transitions >= 0 && state_.timestep >= options_.stop_after_transitions);
  }

  // A finished episode, or one cut short by a lost instance (lost = 1; `episode` is then the
  // number of finished episodes so far).
  void WriteEpisodeRow(const SlotState& slot, bool lost) {
    const double wall_s = std::chrono::duration<double>(Clock::now() - run_start_).count();
    episodes_csv_->Row({static_cast<double>(state_.timestep), static_cast<double>(state_.episodes),
                        static_cast<double>(slot.episode_cubes), slot.episode_reward, slot.episode_distance_m,
                        static_cast<double>(slot.episode_steps), wall_s, lost ? 1.0 : 0.0});
    episodes_csv_->Flush();
  }

  void EndEpisode(const SlotState& slot) {
    WriteEpisodeRow(slot, false);
    state_.recent_cubes.push_back(slot.episode_cubes);
    if (state_.recent_cubes.size() > 20) state_.recent_cubes.erase(state_.recent_cubes.begin());
    train_tb_->AddScalar("cumulative_cubes", slot.episode_cubes, state_.timestep);
    train_tb_->AddScalar("cumulative_distance", slot.episode_distance_m, state_.timestep);
    train_tb_->AddScalar("cumulative_reward", slot.episode_reward, state_.timestep);
    train_tb_->AddScalar("episodes", static_cast<double>(state_.episodes), state_.timestep);
    train_tb_->Flush();
    if (config_.policy_type == PolicyType::kDenseActionSpace && state_.episodes % config_.visualization_freq_episodes == 0 &&
        replay_->size() > 0) {
      // The most recent stored state, its Q map and the greedy pixel.
      const Transition& latest = replay_->transition((replay_->total_pushed() - 1) % replay_->capacity());
      const sim::Observation state = replay_->FrameObservation(latest.state);
      const std::vector<float> q = agent_->QValues(state.data.data(), 1);
      const Picture picture =
          StateAndQMapPicture(state, q, Argmax(q.data(), static_cast<int>(q.size())));
      visual_tb_->AddPngImage("output", picture.png, picture.height, picture.width, picture.channels, state_.timestep);
      visual_tb_->Flush();
      WritePicture(picture, (out_ / "q_map_latest.png").string());
    }
  }

  double RecentCubes() const {
    if (state_.recent_cubes.empty()) return std::nan("");
    return std::accumulate(state_.recent_cubes.begin(), state_.recent_cubes.end(), 0.0) / state_.recent_cubes.size();
  }

  void LogSteps() {
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last_log_time_).count();
    const double steps_per_s = dt > 0 ? (state_.timestep - last_log_timestep_) / dt : 0.0;
    last_log_time_ = now;
    last_log_timestep_ = state_.timestep;
    steps_per_s_ = steps_per_s;
    steps_csv_->Row({static_cast<double>(state_.timestep), static_cast<double>(state_.episodes), Epsilon(),
                     loss_.Mean(), td_error_.Mean(), q_min_.Mean(), q_max_.Mean(), grad_norm_.Mean(), steps_per_s,
                     RecentCubes()});
    steps_csv_->Flush();
    const std::int64_t t = state_.timestep;
    if (loss_.count) {
      train_tb_->AddScalar("loss", loss_.Mean(), t);
      train_tb_->AddScalar("td_error", td_error_.Mean(), t);
      train_tb_->AddScalar("q_value_min", q_min_.Mean(), t);
      train_tb_->AddScalar("q_value_max", q_max_.Mean(), t);
      train_tb_->AddScalar("grad_norm", grad_norm_.Mean(), t);
    }
    train_tb_->AddScalar("epsilon", Epsilon(), t);
    train_tb_->AddScalar("steps_per_s", steps_per_s, t);
    last_loss_ = loss_.count ? loss_.Mean() : last_loss_;
    loss_.Reset();
    td_error_.Reset();
    q_min_.Reset();
    q_max_.Reset();
    grad_norm_.Reset();
  }

  void ShowProgress(bool force) {
    if (!options_.show_progress) return;
    const auto now = Clock::now();
    if (!force && now - last_progress_ < std::chrono::seconds(1)) return;
    last_progress_ = now;
    const std::int64_t total = config_.total_timesteps_with_warm_up();
    // Rate and ETA from the last ~30 s only: the random warm-up is far faster than training, so
    // an average since the start would promise far too early an end.
    progress_samples_.emplace_back(now, state_.timestep);
    const bool warming_up = state_.timestep < config_.learning_starts;
    while (progress_samples_.size() > 1 &&
           (now - progress_samples_.front().first > std::chrono::seconds(30) ||
            (!warming_up && progress_samples_.front().second < config_.learning_starts))) {
      progress_samples_.pop_front();  // too old, or from the warm-up once training has begun
    }
    const auto& [oldest_time, oldest_timestep] = progress_samples_.front();
    const double window_s = std::chrono::duration<double>(now - oldest_time).count();
    const double rate = window_s > 0 ? (state_.timestep - oldest_timestep) / window_s : 0.0;
    // While warming up, the training rate is not known yet: no ETA rather than a wrong one.
    const double eta = rate > 0 && !warming_up ? (total - state_.timestep) / rate : std::nan("");
    std::fprintf(stderr, "%s%s [%lld/%lld] %.2f steps/s ETA %s eps %.3f loss %.4g episodes %lld cubes/ep %.2f   ",
                 isatty(2) ? "\r" : "", warming_up ? "random warm-up" : "training",
                 static_cast<long long>(state_.timestep), static_cast<long long>(total), rate,
                 FormatDuration(eta).c_str(), Epsilon(), last_loss_, static_cast<long long>(state_.episodes),
                 RecentCubes());
    if (!isatty(2)) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

  // Restores the newest usable checkpoint (ReplayEpisodesInProgress follows once the logs are open).
  void LoadCheckpointToResume() {
    CheckpointExpectations expected;
    expected.run_seed = config_.seed;
    expected.num_slots = env_->size();
    expected.num_actions = env_->spec().num_actions;
    expected.learning_starts = config_.learning_starts;
    expected.batch_size = config_.batch_size;
    expected.replay_capacity = config_.replay_buffer_size;
    expected.updates_per_transition = config_.updates_per_transition;
    LoadedCheckpoint loaded;
    try {
      loaded = LoadNewestUsableCheckpoint((out_ / "checkpoints").string(), expected, *agent_, *replay_);
    } catch (const std::exception& error) {
      throw std::runtime_error("--resume " + out_.string() + ": " + error.what());
    }
    state_ = std::move(loaded.state);
    resumed_from_ = loaded.path;
    start_timestep_ = state_.timestep;
  }

  // Replays each slot's episode in progress into its fresh instance; one that cannot be
  // replayed (its server is lost) is a lost episode.
  void ReplayEpisodesInProgress() {
    std::int64_t replayed = 0;
    for (int s = 0; s < env_->size(); ++s) {
      SlotState& slot = state_.slots[s];
      if (slot.needs_reset) continue;
      std::vector<SlotOutcome> outcome = env_->Run({{s, SlotCommand::Kind::kReset, 0, slot.episode_seed}});
      for (std::size_t i = 0; outcome[0].ok && i < slot.episode_actions.size(); ++i) {
        outcome = env_->Run({{s, SlotCommand::Kind::kStep, slot.episode_actions[i], 0}});
        ++replayed;
      }
      if (!outcome[0].ok) {
        Absorb({s, SlotCommand::Kind::kStep, 0, 0}, std::move(outcome[0]));  // a lost episode
        continue;
      }
      if (outcome[0].observation.data != replay_->FrameObservation(slot.current_frame).data) {
        spdlog::warn("slot {}: replaying {} actions did not reproduce the checkpointed observation; "
                     "continuing from the replayed state", s, slot.episode_actions.size());
        replay_->ReleaseFrame(slot.current_frame);
        slot.current_frame = replay_->AddFrame(outcome[0].observation);
      }
    }
    spdlog::info("resumed {} at transition {} (episode {}), replayed {} actions", resumed_from_, state_.timestep,
                 state_.episodes, replayed);
  }

  TrainerOptions options_;
  LearnerConfig config_;
  fs::path out_;
  std::unique_ptr<VectorEnv> env_;
  ObservationShape shape_;
  std::unique_ptr<DqnAgent> agent_;
  std::unique_ptr<ReplayBuffer> replay_;
  std::string config_yaml_;
  TrainingState state_;
  TransitionBatch batch_;
  std::unique_ptr<CsvLog> episodes_csv_, steps_csv_;
  std::unique_ptr<TensorBoardWriter> train_tb_, visual_tb_;
  std::vector<double> losses_;
  std::vector<std::int64_t> transitions_per_slot_;
  Meter loss_, td_error_, q_min_, q_max_, grad_norm_;
  double last_loss_ = std::nan("");
  double steps_per_s_ = 0.0;
  Clock::time_point run_start_ = Clock::now();
  Clock::time_point last_log_time_, last_progress_;
  std::deque<std::pair<Clock::time_point, std::int64_t>> progress_samples_;  // (when, timestep), last 30 s
  std::int64_t last_log_timestep_ = 0;
  std::int64_t start_timestep_ = 0;
  std::string resumed_from_;
};

}  // namespace

TrainerResult Train(const TrainerOptions& options) { return TrainingRun(options).Go(); }

std::string DefaultRunDirectory(const LearnerConfig& config) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%dT%H%M%S", std::localtime(&now));
  return (fs::path("runs") / (std::string(stamp) + "-" + config.experiment_name)).string();
}

}  // namespace sam::learner
