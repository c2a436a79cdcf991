// Checkpoints of a training run: <run>/checkpoints/checkpoint_<transitions>/ holding the online
// and target networks, the optimizer, the replay buffer, state.json (counters, generators,
// episodes in progress) and config.yml. Written into a .tmp directory and renamed; then
// <run>/checkpoints/latest names it (also temp + rename); older checkpoints are removed.
#pragma once

#include <optional>
#include <string>

#include "learner/dqn_agent.h"
#include "learner/replay_buffer.h"
#include "learner/training_state.h"

namespace sam::learner {

void SaveCheckpoint(const std::string& checkpoints_dir, const DqnAgent& agent, const ReplayBuffer& replay,
                    const TrainingState& state, const std::string& config_yaml);

// Path of the newest complete checkpoint, or nullopt when there is none.
std::optional<std::string> LatestCheckpoint(const std::string& checkpoints_dir);

// Loads into objects built from the same config. Throws std::runtime_error naming the path.
TrainingState LoadCheckpoint(const std::string& checkpoint_path, DqnAgent& agent, ReplayBuffer& replay);

// Writes `text` to `path` through a temp file and a rename.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace sam::learner
