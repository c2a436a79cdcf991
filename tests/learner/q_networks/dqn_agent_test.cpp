// The agent: a train step on a fixed batch (SGD and Adam), seeded initialisation, the optimizer's
// state through Save and Load.
#include "learner/q_networks/dqn_agent.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <vector>

namespace sam::learner {
namespace {

TransitionBatch FixedBatch() {
  TransitionBatch batch;
  batch.size = 4;
  batch.shape = {4, 96, 96};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  batch.states.resize(4 * batch.shape.floats());
  for (float& v : batch.states) v = uniform(rng);
  batch.next_states.assign(batch.states.size(), 0.0f);
  batch.actions = {0, 100, 5000, 9215};
  batch.rewards = {1.0f, 0.0f, 1.0f, 0.5f};
  batch.ministeps = {1.0f, 1.0f, 1.0f, 1.0f};
  batch.nonterminal = {0.0f, 0.0f, 0.0f, 0.0f};
  return batch;
}

class DqnAgentOptimizers : public ::testing::TestWithParam<OptimizerKind> {
 protected:
  DqnSettings Settings() const {
    DqnSettings settings;
    settings.network = MakeNetworkShape("small", NetworkHead::kDenseActionMap, 4, 1);
    settings.device = "cpu";
    settings.init_seed = 1;
    settings.optimizer = GetParam();
    if (GetParam() == OptimizerKind::kAdam) settings.learning_rate = 1e-3;
    return settings;
  }
};

TEST_P(DqnAgentOptimizers, TrainStepReducesLossOnAFixedBatch) {
  DqnAgent agent(Settings());
  const TransitionBatch batch = FixedBatch();
  const double first = agent.TrainStep(batch).loss;
  double last = first;
  for (int i = 0; i < 20; ++i) last = agent.TrainStep(batch).loss;
  EXPECT_LT(last, first * 0.5);
}

// The optimizer's state (momentum, Adam's moments) is saved with the networks: a loaded agent's
// next step is the saved agent's next step.
TEST_P(DqnAgentOptimizers, SaveAndLoadKeepTheOptimizersState) {
  const TransitionBatch batch = FixedBatch();
  DqnAgent saved(Settings());
  for (int i = 0; i < 3; ++i) saved.TrainStep(batch);
  const auto dir =
      std::filesystem::temp_directory_path() / ("sam_dqn_agent_test_" + std::to_string(static_cast<int>(GetParam())));
  std::filesystem::create_directories(dir);
  saved.Save(dir.string());
  DqnAgent loaded(Settings());
  loaded.Load(dir.string());
  EXPECT_EQ(loaded.TrainStep(batch).loss, saved.TrainStep(batch).loss);
  EXPECT_EQ(loaded.TrainStep(batch).loss, saved.TrainStep(batch).loss);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(SgdAndAdam, DqnAgentOptimizers, ::testing::Values(OptimizerKind::kSgd, OptimizerKind::kAdam));

TEST(DqnAgent, SameSeedSameNetwork) {
  DqnSettings settings;
  settings.network = MakeNetworkShape("small", NetworkHead::kDenseActionMap, 4, 1);
  settings.device = "cpu";
  settings.init_seed = 11;
  DqnAgent a(settings), b(settings);
  std::vector<float> state(4 * 96 * 96, 0.25f);
  EXPECT_EQ(a.QValues(state.data(), 1), b.QValues(state.data(), 1));
  settings.init_seed = 12;
  DqnAgent c(settings);
  EXPECT_NE(a.QValues(state.data(), 1), c.QValues(state.data(), 1));
}

}  // namespace
}  // namespace sam::learner
