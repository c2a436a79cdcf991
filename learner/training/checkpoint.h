// Checkpoints of a training run: <run>/checkpoints/checkpoint_<transitions>/ holding the online
// and target networks, the optimizer, the replay buffer, state.json (counters, generators,
// episodes in progress), config.yml and manifest.json (the format version and every file's
// size and CRC-32C). Written into a .tmp folder, every file and the folder fsynced, renamed;
// then <run>/checkpoints/latest names it (also temp + fsync + rename). The two newest
// checkpoints are kept, so that one that fails its checks has a predecessor to fall back to.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "learner/q_networks/dqn_agent.h"
#include "learner/replay/replay_buffer.h"
#include "learner/replay/training_state.h"

namespace sam::learner {

// Version 1: no manifest (before checksums). Version 2: manifest.json with CRC-32Cs.
inline constexpr int kCheckpointFormatVersion = 2;

// A checkpoint in a format this build does not read: no fallback, the user must choose.
class CheckpointFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A checkpoint that fails its checks; what() names the checkpoint, the file and the values.
class CorruptCheckpointError : public std::runtime_error {
 public:
  CorruptCheckpointError(const std::string& checkpoint, const std::string& file, const std::string& what);
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// What the run resuming from a checkpoint knows, to check the checkpoint's state against.
struct CheckpointExpectations {
  std::uint64_t run_seed = 0;
  int num_slots = 1;
  int num_actions = 1;
  int learning_starts = 0;
  int batch_size = 1;
  int replay_capacity = 1;
  int updates_per_transition = 1;
};

void SaveCheckpoint(const std::string& checkpoints_dir, const DqnAgent& agent, const ReplayBuffer& replay,
                    const TrainingState& state, const std::string& config_yaml);

// The checkpoint folders in `checkpoints_dir`, newest first (empty when there is none).
std::vector<std::string> ListCheckpoints(const std::string& checkpoints_dir);

// Verifies one checkpoint and loads it into objects built from the same config. Throws
// CorruptCheckpointError (which file, which values), CheckpointFormatError, or
// std::runtime_error for a checkpoint of another shape of run (another number of instances).
TrainingState LoadCheckpoint(const std::string& checkpoint_path, const CheckpointExpectations& expected,
                             DqnAgent& agent, ReplayBuffer& replay);

struct LoadedCheckpoint {
  std::string path;
  TrainingState state;
  std::vector<std::string> rejected;  // why each newer checkpoint was not used
};
// The newest checkpoint that passes its checks; each one that fails is logged as a warning that
// names it, the file and the checkpoint used instead. Throws std::runtime_error when there is
// none (listing why each failed), and CheckpointFormatError at once.
LoadedCheckpoint LoadNewestUsableCheckpoint(const std::string& checkpoints_dir, const CheckpointExpectations& expected,
                                            DqnAgent& agent, ReplayBuffer& replay);

}  // namespace sam::learner
