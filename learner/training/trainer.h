// One training run (docs/LEARNER.md, "What a run does"): the actor loop on a VectorEnv (actor_loop.h), transitions into
// the replay buffer, the learner step (learner_step.h: double-DQN updates, target copies), the run logger
// (run_logger.h: CSV, TensorBoard, pictures) and progress line, checkpoints and resume, and policy.pt at the end.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "learner/config/learner_config.h"
#include "learner/vector_env/vector_env.h"

namespace sam::learner {

struct TrainerOptions {
  LearnerConfig config;
  std::string out_dir;  // run directory (created)
  std::string device = "auto";
  int num_envs = 1;                  // in-process instances (when servers is empty)
  std::vector<std::string> servers;  // remote sam_env_servers
  int envs_per_server = 1;
  ServerConnection connection;  // token and TLS for the servers
  bool resume = false;          // continue from the newest usable checkpoint in out_dir
  // With resume: train on the environments given here rather than on those the run was
  // started with (out_dir/environments.json: the instances or servers and the TLS settings).
  bool override_environments = false;
  bool show_progress = true;                 // live progress line on stderr
  std::int64_t stop_after_transitions = -1;  // stop early (after that transition's checkpoint)
  // When it becomes true (e.g. on SIGINT), the run checkpoints where it is and returns with
  // TrainerResult::interrupted; --resume continues it. May be null.
  const std::atomic<bool>* interrupt = nullptr;
};

struct TrainerResult {
  std::int64_t transitions = 0;
  std::int64_t episodes = 0;
  std::int64_t lost_episodes = 0;
  double wall_s = 0.0;
  std::vector<double> losses;  // the last kLossWindow (learner_step.h) gradient steps of this process, in order
  double replay_bytes_per_transition = 0.0;
  std::size_t replay_bytes = 0;
  std::vector<std::int64_t> transitions_per_slot;  // stored by each instance in this process
  std::string environments;                        // what the run trained on ("2 server(s) x 2 instance(s)")
  std::string resumed_from;                        // the checkpoint folder; empty for a fresh run
  std::int64_t steps_in_progress = 0;              // transitions of the episodes still running at the end
  std::int64_t total_transitions = 0;              // the budget: learning_starts + total_timesteps
  bool interrupted = false;                        // stopped by TrainerOptions::interrupt, checkpointed
  // Where this process's wall time went: choosing actions and stepping the environments, drawing
  // minibatches from the replay, and the gradient updates; the rest (storing transitions,
  // checkpoints, logs) is wall_s less these.
  double acting_s = 0.0;
  double sampling_s = 0.0;
  double updating_s = 0.0;
};

TrainerResult Train(const TrainerOptions& options);

// The default run directory: runs/<YYYYmmddTHHMMSS>-<experiment_name>.
std::string DefaultRunDirectory(const LearnerConfig& config);

}  // namespace sam::learner
