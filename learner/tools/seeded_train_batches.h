// Minibatches drawn from a seed alone, for comparing one training step with another implementation's
// (sam_train_step_probe, scripts/fidelity/compare_trainer.py and the test against the authors' figures):
// states in the value ranges of real dense-action-map observations, rewards, ministeps and terminal
// transitions as the environment gives them. The same seed gives the same batches on every platform (the
// draws are mapped from std::mt19937_64's outputs by this file, not by <random>'s distributions).
#pragma once

#include <cstdint>
#include <vector>

#include "learner/replay/replay_buffer.h"

namespace sam::learner {

struct SeededBatchSpec {
  int batch_count = 10;
  int batch_size = 32;
  ObservationShape shape{4, 96, 96};  // channels: overhead map, robot, then distance channels
  std::int64_t num_actions = 96 * 96;
  std::uint64_t seed = 0;
};

// Each state: channel 0 the overhead map (k/8 for k in 0..5 in 6x6-pixel patches), channel 1 the robot's
// disk (sim::RobotChannel), every further channel a distance channel (metres / sqrt(2) x 0.25 from a random
// point, shifted to a minimum of 0; 0 where the overhead map's k = 2, standing in for obstacles).
// Actions uniform over num_actions. Rewards: a partial reward in [-0.5, 0.5], plus 1 (a cube in) with
// probability 0.1, minus 0.25 (a penalty) with probability 0.1; all times 5 in every third batch (k % 3 == 2),
// so that TD errors pass 1 and the Huber loss's linear part is exercised too. Ministeps in [0, 4.5], 0 with
// probability 0.1. Terminal with probability 0.15; in batch k the transition k % batch_size is terminal and
// the one after it is not, so that a batch holds both kinds. Terminal transitions have zero next states, as
// ReplayBuffer::Sample gives them.
// Throws std::invalid_argument for a batch_count below 1, a batch_size below 2, fewer than 2 channels, a
// state size other than the robot channel's or num_actions below 1, naming the value.
std::vector<TransitionBatch> SeededTrainBatches(const SeededBatchSpec& spec);

}  // namespace sam::learner
