// The agent: a train step on a fixed batch, seeded initialisation.
#include "learner/q_networks/dqn_agent.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace sam::learner {
namespace {

TEST(DqnAgent, TrainStepReducesLossOnAFixedBatch) {
  DqnSettings settings;
  settings.network = MakeNetworkShape("small", NetworkHead::kDenseActionMap, 4, 1);
  settings.device = "cpu";
  settings.init_seed = 1;
  DqnAgent agent(settings);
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
  const double first = agent.TrainStep(batch).loss;
  double last = first;
  for (int i = 0; i < 20; ++i) last = agent.TrainStep(batch).loss;
  EXPECT_LT(last, first * 0.5);
}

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
