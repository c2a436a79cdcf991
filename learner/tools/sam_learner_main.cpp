// sam_learner: trains a policy (docs/LEARNER.md). Flags only; the work is in trainer.h.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "learner/config/config_loading.h"
#include "learner/q_networks/device.h"
#include "learner/training/trainer.h"
#include "learner/vector_env/server_flags.h"
#include "server/cli/exit_codes.h"
#include "server/sim/config_key_listing.h"

namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void OnInterrupt(int) { g_interrupted.store(true); }

}  // namespace

int main(int argc, char** argv) {
  using namespace sam::learner;
  // Logs and progress on stderr; stdout carries only the machine-readable result.
  spdlog::set_default_logger(spdlog::stderr_color_mt("sam_learner"));
  CLI::App app{"Train a spatial-action-maps policy with double DQN"};
  ConfigSources sources;
  TrainerOptions options;
  ServerFlags server_flags;
  std::string resume_dir;
  bool dry_run = false, list_keys = false, no_progress = false;
  app.add_option("--config", sources.config_path, "experiment YAML (the authors' format)")->check(CLI::ExistingFile);
  app.add_option("--env", sources.env_name, "preset environment: SmallEmpty, SmallColumns, LargeColumns, LargeDivider");
  app.add_option("--set", sources.overrides, "key=value override (repeatable)");
  app.add_option("--out", options.out_dir, "run directory (default runs/<timestamp>-<experiment>)");
  app.add_option("--resume", resume_dir, "continue the run in this directory from its latest checkpoint");
  app.add_option("--envs", options.num_envs, "in-process environment instances stepped in parallel")
      ->check(CLI::PositiveNumber);
  server_flags.AddTo(app);
  app.add_option("--device", options.device, "auto, cpu or cuda")->check(CLI::IsMember({"auto", "cpu", "cuda"}));
  int threads = 0;
  app.add_option("--threads", threads, "CPU threads for the network (default: one per core)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stop-after", options.stop_after_transitions, "stop after this many transitions (for tests)");
  app.add_flag("--dry-run", dry_run, "validate and print the resolved config as JSON, then exit");
  app.add_flag("--list-keys", list_keys,
               "print every config key with its type, value (after --env, --config and --set) and meaning, then exit");
  app.add_flag("--no-progress", no_progress, "no live progress line");
  if (const auto exit_code = sam::cli::ParseFlags(app, argc, argv)) return *exit_code;
  try {
    SetComputeThreads(threads);
    KeepFreedTensorMemory();
    if (!resume_dir.empty()) {
      if (!sources.config_path.empty())
        throw std::invalid_argument("--resume uses the run's own config.yml; drop --config");
      sources.config_path = (std::filesystem::path(resume_dir) / "config.yml").string();
      if (!std::filesystem::exists(sources.config_path)) {
        throw std::invalid_argument("--resume " + resume_dir + ": no config.yml there");
      }
      options.out_dir = resume_dir;
      options.resume = true;
    }
    options.config = LoadConfig(sources);
    if (dry_run) {
      std::cout << ToJson(options.config) << std::endl;
      return 0;
    }
    if (list_keys) {
      std::cout << sam::sim::FormatKeyListing(LearnerConfigFields(), options.config);
      return 0;
    }
    if (options.out_dir.empty()) {
      options.out_dir = options.config.log_dir ? *options.config.log_dir : DefaultRunDirectory(options.config);
    }
    options.servers = server_flags.ServerList();
    options.envs_per_server = server_flags.envs_per_server;
    options.connection = server_flags.Connection();
    // --resume trains on the run's own environments unless these say otherwise.
    options.override_environments = app.count("--envs") + app.count("--servers") + app.count("--envs-per-server") > 0;
    options.show_progress = !no_progress;
    // Ctrl-C (or SIGTERM): checkpoint where the run is and say how to continue.
    options.interrupt = &g_interrupted;
    std::signal(SIGINT, OnInterrupt);
    std::signal(SIGTERM, OnInterrupt);
    const TrainerResult result = Train(options);
    std::printf(
        "{\"transitions\": %lld, \"total_transitions\": %lld, \"episodes\": %lld, \"lost_episodes\": %lld, "
        "\"wall_s\": %.1f, \"acting_s\": %.1f, \"replay_sampling_s\": %.1f, \"updating_s\": %.1f, "
        "\"replay_bytes_per_transition\": %.0f, \"interrupted\": %s, \"out\": \"%s\"}\n",
        static_cast<long long>(result.transitions), static_cast<long long>(result.total_transitions),
        static_cast<long long>(result.episodes), static_cast<long long>(result.lost_episodes), result.wall_s,
        result.acting_s, result.sampling_s, result.updating_s, result.replay_bytes_per_transition,
        result.interrupted ? "true" : "false", options.out_dir.c_str());
    return result.interrupted ? sam::cli::kExitInterrupted : sam::cli::kExitSuccess;
  } catch (const std::exception& error) {  // a bad flag or config value (LearnerConfigError, sim::ConfigError) exits 2
    spdlog::error("{}", error.what());
    return sam::cli::ExitCodeFor(error);
  }
}
