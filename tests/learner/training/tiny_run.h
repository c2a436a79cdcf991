// A tiny training run for the tests: SmallEmpty, the small network, 40 transitions, CPU.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "learner/config/config_loading.h"
#include "learner/training/trainer.h"

namespace sam::learner {

inline LearnerConfig TinyConfig() {
  ConfigSources sources;
  sources.env_name = "SmallEmpty";
  sources.overrides = {"network=small",
                       "learning_starts=10",
                       "total_timesteps=30",
                       "batch_size=4",
                       "replay_buffer_size=64",
                       "checkpoint_freq=10",
                       "target_update_freq=7",
                       "exploration_timesteps=20",
                       "log_freq_steps=5",
                       "inactivity_cutoff=6",
                       "visualization_freq_episodes=1",
                       "seed=5"};
  return LoadConfig(sources);
}

inline TrainerOptions Options(const std::string& name) {
  TrainerOptions options;
  options.config = TinyConfig();
  options.out_dir = (std::filesystem::temp_directory_path() / name).string();
  std::filesystem::remove_all(options.out_dir);
  options.device = "cpu";
  options.show_progress = false;
  return options;
}

inline int CountLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines;
}

}  // namespace sam::learner
