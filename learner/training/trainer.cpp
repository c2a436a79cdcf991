#include "learner/training/trainer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "learner/config/epsilon_schedule.h"
#include "learner/outputs/q_map_picture.h"
#include "learner/q_networks/dqn_agent.h"
#include "learner/q_networks/weight_health.h"
#include "learner/replay/replay_buffer.h"
#include "learner/replay/training_state.h"
#include "learner/training/actor_loop.h"
#include "learner/training/checkpoint.h"
#include "learner/training/learner_step.h"
#include "learner/training/progress_line.h"
#include "learner/training/run_environments.h"
#include "learner/training/run_logger.h"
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
  settings.optimizer = config.optimizer == "adam"    ? OptimizerKind::kAdam
                       : config.optimizer == "adamw" ? OptimizerKind::kAdamW
                                                     : OptimizerKind::kSgd;
  settings.memory_format =
      config.memory_format == "channels_last" ? MemoryFormat::kChannelsLast : MemoryFormat::kContiguous;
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

// Owns one run: its environments, agent and replay; each round it has the actor act, stores
// the transitions, has the learner step learn and the logger log, and checkpoints on schedule;
// it resumes from a checkpoint and exports the policy.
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
    agent_ = std::make_unique<DqnAgent>(MakeDqnSettings(config_, spec, options.device));
    replay_ = std::make_unique<ReplayBuffer>(config_.replay_buffer_size,
                                             ObservationShape{spec.channels, spec.height, spec.width}, env_->size());
    learner_ = std::make_unique<LearnerStep>(*agent_, *replay_, config_);
    actor_ = std::make_unique<ActorLoop>(*env_, agent_.get());
    config_yaml_ = ToYaml(config_);
    state_.action_rng.seed(config_.seed * 2 + 1);
    state_.replay_rng.seed(config_.seed * 2 + 2);
    state_.slots.resize(env_->size());
    transitions_per_slot_.assign(env_->size(), 0);
    if (options.resume) LoadCheckpointToResume();
    files::WriteFileAtomically((out_ / "config.yml").string(), config_yaml_);
    files::WriteFileAtomically((out_ / kEnvironmentsFile).string(), EnvironmentsToJson(options_));
    logger_ = std::make_unique<RunLogger>(out_, options.resume ? &state_ : nullptr, run_start_);
    if (options.resume) ReplayEpisodesInProgress();
    spdlog::info("run {}: {} on {}, network '{}' ({} parameters) on {}", out_.string(), config_.experiment_name,
                 env_->Describe(), config_.network, agent_->parameter_count(), agent_->device_name());
    spdlog::info(
        "budget: {} random warm-up transitions (learning_starts) + {} learning transitions "
        "(total_timesteps, as in the authors' files) = {} transitions in all",
        config_.learning_starts, config_.total_timesteps, config_.total_timesteps_with_warm_up());
    if (config_.optimizer == "adam" && config_.weight_decay > 0) {
      // Adam divides the L2 term by the gradient's own scale, so a weight whose loss gradient is
      // smaller than weight_decay * w moves learning_rate towards zero every step.
      spdlog::warn(
          "optimizer adam with weight_decay {}: the decay is L2 inside Adam's normalised step, which pulls "
          "every weight with a small loss gradient learning_rate ({}) towards zero per update (SmallEmpty "
          "runs lost 53-76% of their convolution weights this way, docs/RESULTS.md); set weight_decay 0 "
          "or use optimizer adamw (decoupled decay)",
          config_.weight_decay, config_.learning_rate);
    }
  }

  TrainerResult Go() {
    const auto start = Clock::now();
    logger_->StartTiming(state_.timestep);
    const std::int64_t total = config_.total_timesteps_with_warm_up();
    bool stop = state_.timestep >= total;
    bool interrupted = false;
    while (!stop) {
      if (options_.interrupt != nullptr && options_.interrupt->load()) {
        interrupted = true;
        break;
      }
      std::vector<SlotCommand> commands = NextCommands();
      const auto acting = Clock::now();
      const std::vector<SlotOutcome> outcomes = actor_->Act(commands, Epsilon(), state_.action_rng);
      acting_s_ += std::chrono::duration<double>(Clock::now() - acting).count();
      for (std::size_t k = 0; k < outcomes.size() && !stop; ++k) stop = Absorb(commands[k], outcomes[k]);
      ShowProgress(false);
    }
    ShowProgress(true);
    if (options_.show_progress) std::fputc('\n', stderr);
    if (interrupted) {
      SaveCheckpoint((out_ / "checkpoints").string(), *agent_, *replay_, state_, config_yaml_);
      agent_->ExportPolicy((out_ / "policy.pt").string());
      spdlog::warn(
          "interrupted at transition {} of {}; checkpoint saved in {} (policy.pt is the policy so far); "
          "continue with: sam_learner --resume {}",
          state_.timestep, total, (out_ / "checkpoints").string(), out_.string());
    }
    const bool finished = state_.timestep >= total;
    if (finished) {
      agent_->ExportPolicy((out_ / "policy.pt").string());
      files::WriteFileAtomically(out_ / "success", "\n");
    }
    logger_->Flush();
    TrainerResult result;
    result.transitions = state_.timestep;
    result.episodes = state_.episodes;
    result.lost_episodes = state_.lost_episodes;
    result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    result.losses = learner_->RecentLosses();
    result.transitions_per_slot = transitions_per_slot_;
    result.replay_bytes_per_transition = replay_->bytes_per_transition();
    result.replay_bytes = replay_->bytes_in_use();
    result.environments = env_->Describe();
    result.resumed_from = resumed_from_;
    result.total_transitions = total;
    result.interrupted = interrupted;
    result.acting_s = acting_s_;
    result.sampling_s = learner_->sampling_s();
    result.updating_s = learner_->updating_s();
    for (const SlotState& slot : state_.slots) result.steps_in_progress += slot.needs_reset ? 0 : slot.episode_steps;
    spdlog::info("run {}: {} transitions, {} episodes in {}; replay {:.0f} bytes/transition ({:.1f} MB)", out_.string(),
                 result.transitions, result.episodes, FormatDuration(result.wall_s), result.replay_bytes_per_transition,
                 result.replay_bytes / 1e6);
    const double wall_s = std::max(result.wall_s, 1e-9);
    spdlog::info("run {}: time in acting {:.0f}%, replay sampling {:.0f}%, updates {:.0f}%, the rest {:.0f}%",
                 out_.string(), 100 * result.acting_s / wall_s, 100 * result.sampling_s / wall_s,
                 100 * result.updating_s / wall_s,
                 100 * (wall_s - result.acting_s - result.sampling_s - result.updating_s) / wall_s);
    const WeightHealth weights = MeasureWeightHealth(agent_->OnlineParameters());
    spdlog::info("run {}: {:.0f}% of the {} convolution weights are below {} (a fresh network: about 1%)",
                 out_.string(), 100 * weights.share_near_zero, weights.convolution_weights, weights.threshold);
    return result;
  }

 private:
  // Every slot resets (with its next episode's seed) or steps (the actor chooses the action).
  std::vector<SlotCommand> NextCommands() {
    std::vector<SlotCommand> commands;
    for (int s = 0; s < env_->size(); ++s) {
      SlotState& slot = state_.slots[s];
      SlotCommand command;
      command.slot = s;
      if (slot.needs_reset) {
        command.kind = SlotCommand::Kind::kReset;
        slot.episode_seed = EpisodeSeed(config_.seed, s, slot.episodes_started);
        command.seed = slot.episode_seed;
      }
      commands.push_back(command);
    }
    return commands;
  }

  double Epsilon() const {
    return ExplorationEpsilon(state_.timestep, config_.learning_starts, config_.exploration_timesteps,
                              config_.final_exploration);
  }

  // Returns true when the run should stop.
  bool Absorb(const SlotCommand& command, const SlotOutcome& outcome) {
    SlotState& slot = state_.slots[command.slot];
    if (!outcome.ok) {
      if (command.kind == SlotCommand::Kind::kStep) {
        ++state_.lost_episodes;
        spdlog::warn("slot {}: episode lost after {} steps ({})", command.slot, slot.episode_steps, outcome.error);
        ++slot.episodes_started;
        logger_->EpisodeRow(state_, slot, true);
      }
      replay_->ReleaseFrame(slot.current_frame);
      slot.current_frame = kNoFrame;
      slot.needs_reset = true;
      slot.episode_actions.clear();
      slot.episode_steps = 0;
      return false;
    }
    const sim::Observation& observation = env_->observation(command.slot);
    if (command.kind == SlotCommand::Kind::kReset) {
      replay_->ReleaseFrame(slot.current_frame);
      slot.current_frame = replay_->AddFrame(observation);
      slot.needs_reset = false;
      slot.episode_actions.clear();
      slot.episode_reward = 0.0;
      slot.episode_cubes = 0;
      slot.episode_distance_m = 0.0;
      slot.episode_steps = 0;
      return false;
    }
    const sim::StepInfo& info = outcome.info;
    const FrameId next = info.done ? kNoFrame : replay_->AddFrame(observation);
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
    const std::vector<TrainStepStats>& updates = learner_->Learn(t, state_.replay_rng);
    logger_->AddUpdates(updates);
    state_.train_steps += static_cast<std::int64_t>(updates.size());
    state_.timestep = t + 1;

    if (info.done) {
      ++state_.episodes;
      ++slot.episodes_started;
      slot.needs_reset = true;
      EndEpisode(slot);
    }
    if (state_.timestep % config_.log_freq_steps == 0) logger_->StepsRow(state_, Epsilon());
    const std::int64_t total = config_.total_timesteps_with_warm_up();
    if (state_.timestep % config_.checkpoint_freq == 0 || state_.timestep == total) {
      SaveCheckpoint((out_ / "checkpoints").string(), *agent_, *replay_, state_, config_yaml_);
      agent_->ExportPolicy((out_ / "policy.pt").string());
    }
    return state_.timestep >= total ||
           (options_.stop_after_transitions >= 0 && state_.timestep >= options_.stop_after_transitions);
  }

  void EndEpisode(const SlotState& slot) {
    logger_->EpisodeFinished(state_, slot);
    state_.recent_cubes.push_back(slot.episode_cubes);
    if (state_.recent_cubes.size() > 20) state_.recent_cubes.erase(state_.recent_cubes.begin());
    if (config_.policy_type == PolicyType::kDenseActionSpace &&
        state_.episodes % config_.visualization_freq_episodes == 0 && replay_->size() > 0) {
      // The most recent stored state, its Q map and the greedy pixel.
      const Transition& latest = replay_->transition((replay_->total_pushed() - 1) % replay_->capacity());
      const sim::Observation state = replay_->FrameObservation(latest.state);
      const std::vector<float> q = agent_->QValues(state.data.data(), 1);
      logger_->QMapPicture(StateAndQMapPicture(state, q, Argmax(q.data(), static_cast<int>(q.size()))),
                           state_.timestep);
    }
  }

  void ShowProgress(bool force) {
    if (options_.show_progress) progress_.Show(force, state_, Epsilon(), logger_->last_loss());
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
        Absorb({s, SlotCommand::Kind::kStep, 0, 0}, outcome[0]);  // a lost episode
        continue;
      }
      if (env_->observation(s).data != replay_->FrameObservation(slot.current_frame).data) {
        spdlog::warn(
            "slot {}: replaying {} actions did not reproduce the checkpointed observation; "
            "continuing from the replayed state",
            s, slot.episode_actions.size());
        replay_->ReleaseFrame(slot.current_frame);
        slot.current_frame = replay_->AddFrame(env_->observation(s));
      }
    }
    spdlog::info("resumed {} at transition {} (episode {}), replayed {} actions", resumed_from_, state_.timestep,
                 state_.episodes, replayed);
  }

  TrainerOptions options_;
  LearnerConfig config_;
  fs::path out_;
  Clock::time_point run_start_ = Clock::now();
  std::unique_ptr<VectorEnv> env_;
  std::unique_ptr<DqnAgent> agent_;
  std::unique_ptr<ReplayBuffer> replay_;
  std::unique_ptr<LearnerStep> learner_;
  std::unique_ptr<ActorLoop> actor_;
  std::unique_ptr<RunLogger> logger_;
  ProgressLine progress_{config_};
  std::string config_yaml_;
  TrainingState state_;
  std::vector<std::int64_t> transitions_per_slot_;
  std::string resumed_from_;
  double acting_s_ = 0.0;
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
