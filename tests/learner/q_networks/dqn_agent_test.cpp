// The agent: a train step on a fixed batch (SGD, Adam, AdamW), what each does with weight decay,
// seeded initialisation, the optimizer's state through Save and Load, channels-last against contiguous.
#include "learner/q_networks/dqn_agent.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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
    if (GetParam() != OptimizerKind::kSgd) settings.learning_rate = 1e-3;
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

INSTANTIATE_TEST_SUITE_P(SgdAdamAndAdamW, DqnAgentOptimizers,
                         ::testing::Values(OptimizerKind::kSgd, OptimizerKind::kAdam, OptimizerKind::kAdamW));

// On all-zero states the first convolution's weights get no gradient from the loss, only from the
// weight decay, which shows what each optimizer does with it in one step: SGD and AdamW scale the
// weights by (1 - lr * wd); Adam's coupled L2 is normalised like any gradient, so every weight
// moves a whole learning rate towards zero (and one smaller than that crosses it). This is what
// emptied most convolution weights of the SmallEmpty runs trained with adam and weight_decay 1e-4.
class DqnAgentWeightDecay : public ::testing::TestWithParam<OptimizerKind> {};

TEST_P(DqnAgentWeightDecay, AWeightWithoutALossGradient) {
  DqnSettings settings;
  settings.network = MakeNetworkShape("small", NetworkHead::kDenseActionMap, 4, 1);
  settings.device = "cpu";
  settings.init_seed = 2;
  settings.optimizer = GetParam();
  settings.learning_rate = 1e-3;
  settings.weight_decay = 1e-2;
  DqnAgent agent(settings);
  TransitionBatch batch = FixedBatch();
  std::fill(batch.states.begin(), batch.states.end(), 0.0f);
  const std::vector<NamedParameter> before = agent.OnlineParameters();
  ASSERT_EQ(before[0].shape.size(), 4u);
  ASSERT_EQ(before[0].shape[1], 4) << before[0].name << " is not the first convolution";
  agent.TrainStep(batch);
  const std::vector<NamedParameter> after = agent.OnlineParameters();
  const double lr = settings.learning_rate, wd = settings.weight_decay;
  int crossed_zero = 0;
  for (std::size_t i = 0; i < before[0].values.size(); ++i) {
    const double w0 = before[0].values[i], w1 = after[0].values[i];
    if (GetParam() == OptimizerKind::kAdam) {
      if (std::abs(w0) > 1e-4) {
        ASSERT_NEAR(std::abs(w1 - w0), lr, 0.01 * lr) << "weight " << i << " was " << w0;
      }
      if (std::abs(w0) < lr && w0 * w1 < 0) ++crossed_zero;
    } else {
      ASSERT_NEAR(w1, w0 * (1 - lr * wd), 1e-8) << "weight " << i;
    }
  }
  if (GetParam() == OptimizerKind::kAdam) {
    EXPECT_GT(crossed_zero, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(SgdAdamAndAdamW, DqnAgentWeightDecay,
                         ::testing::Values(OptimizerKind::kSgd, OptimizerKind::kAdam, OptimizerKind::kAdamW));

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

// Channels-last changes only the convolutions' summation order: after three updates the two
// layouts hold the same network to float rounding.
class DqnAgentMemoryFormats : public ::testing::TestWithParam<const char*> {};

TEST_P(DqnAgentMemoryFormats, ChannelsLastTrainsTheSameNetworkToFloatRounding) {
  DqnSettings settings;
  settings.network = MakeNetworkShape(GetParam(), NetworkHead::kDenseActionMap, 4, 1);
  settings.device = "cpu";
  settings.init_seed = 3;
  settings.optimizer = OptimizerKind::kAdam;
  settings.learning_rate = 1e-3;
  DqnAgent contiguous(settings);
  settings.memory_format = MemoryFormat::kChannelsLast;
  DqnAgent channels_last(settings);
  const TransitionBatch batch = FixedBatch();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(channels_last.TrainStep(batch).loss, contiguous.TrainStep(batch).loss, 1e-4);
  }
  const auto a = contiguous.OnlineParameters();
  const auto b = channels_last.OnlineParameters();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t t = 0; t < a.size(); ++t) {
    ASSERT_EQ(a[t].name, b[t].name);
    ASSERT_EQ(a[t].shape, b[t].shape);
    float worst = 0.0f;
    for (std::size_t i = 0; i < a[t].values.size(); ++i) {
      worst = std::max(worst, std::abs(a[t].values[i] - b[t].values[i]));
    }
    EXPECT_LT(worst, 1e-4f) << a[t].name;
  }
  std::vector<float> state(batch.states.begin(), batch.states.begin() + batch.shape.floats());
  const std::vector<float> qa = contiguous.QValues(state.data(), 1);
  const std::vector<float> qb = channels_last.QValues(state.data(), 1);
  ASSERT_EQ(qa.size(), qb.size());
  for (std::size_t i = 0; i < qa.size(); ++i) ASSERT_NEAR(qa[i], qb[i], 1e-4) << "action " << i;
}

TEST_P(DqnAgentMemoryFormats, ChannelsLastSaveAndLoadKeepTheNextStep) {
  DqnSettings settings;
  settings.network = MakeNetworkShape(GetParam(), NetworkHead::kDenseActionMap, 4, 1);
  settings.device = "cpu";
  settings.memory_format = MemoryFormat::kChannelsLast;
  settings.optimizer = OptimizerKind::kAdam;
  settings.learning_rate = 1e-3;
  const TransitionBatch batch = FixedBatch();
  DqnAgent saved(settings);
  saved.TrainStep(batch);
  const auto dir = std::filesystem::temp_directory_path() / (std::string("sam_dqn_agent_cl_test_") + GetParam());
  std::filesystem::create_directories(dir);
  saved.Save(dir.string());
  DqnAgent loaded(settings);
  loaded.Load(dir.string());
  EXPECT_EQ(loaded.TrainStep(batch).loss, saved.TrainStep(batch).loss);
  EXPECT_EQ(loaded.TrainStep(batch).loss, saved.TrainStep(batch).loss);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(SmallAndUNet, DqnAgentMemoryFormats, ::testing::Values("small", "unet"));

}  // namespace
}  // namespace sam::learner
