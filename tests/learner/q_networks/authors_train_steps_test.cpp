// Our training step against the authors' train(), without their code: tests/learner/fixtures/
// authors_train_steps_small.json holds what their train() gave (loss, gradient norm, each tensor's sum
// after each step) from our initial weights on the seeded batches of learner/tools/seeded_train_batches.h;
// scripts/fidelity/compare_trainer.py --write-fixture wrote it (docs/LEARNER.md, "The trainer beside the
// authors'").
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "learner/q_networks/dqn_agent.h"
#include "learner/tools/seeded_train_batches.h"

namespace sam::learner {
namespace {

constexpr double kRelativeTolerance = 1e-5;
constexpr double kTiny = 1e-30;

nlohmann::json ReadFixture(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the fixture '" + path + "'");
  return nlohmann::json::parse(in);
}

struct TensorSums {
  double sum = 0.0;
  double abs_sum = 0.0;
};

std::map<std::string, TensorSums> SumsOf(const std::vector<NamedParameter>& parameters) {
  std::map<std::string, TensorSums> sums;
  for (const NamedParameter& parameter : parameters) {
    TensorSums& s = sums[parameter.name];
    for (float v : parameter.values) {
      s.sum += v;
      s.abs_sum += std::abs(v);
    }
  }
  return sums;
}

double Relative(double ours, double theirs) { return std::abs(ours - theirs) / std::max(std::abs(theirs), kTiny); }

// Each tensor whose sum is off by more than the tolerance times the sum of its absolute values (the scale
// of float32 rounding in the sum), as "name: ours vs theirs" lines.
std::string SumsOutsideTolerance(const std::map<std::string, TensorSums>& ours, const nlohmann::json& sums,
                                 const nlohmann::json& abs_sums) {
  std::string differing;
  for (const auto& [name, theirs] : sums.items()) {
    const double scale = abs_sums.is_null() ? ours.at(name).abs_sum : abs_sums.at(name).get<double>();
    if (std::abs(ours.at(name).sum - theirs.get<double>()) > kRelativeTolerance * scale + kTiny) {
      differing += "\n  " + name + ": ours " + std::to_string(ours.at(name).sum) + ", theirs " +
                   std::to_string(theirs.get<double>()) + " (sum of |values| " + std::to_string(scale) + ")";
    }
  }
  return differing;
}

TEST(AuthorsTrainSteps, SmallNetworkMatchesTheirTrainOnSeededBatches) {
  const nlohmann::json fixture = ReadFixture(SAM_SOURCE_DIR "/tests/learner/fixtures/authors_train_steps_small.json");
  // The settings the fixture was made with are the paper's, which DqnSettings holds by default.
  DqnSettings settings;
  settings.network = MakeNetworkShape(fixture.at("network").get<std::string>(), NetworkHead::kDenseActionMap, 4, 1);
  settings.device = "cpu";
  settings.init_seed = fixture.at("init_seed").get<std::uint64_t>();
  EXPECT_EQ(fixture.at("learning_rate").get<double>(), settings.learning_rate);
  EXPECT_EQ(fixture.at("momentum").get<double>(), settings.momentum);
  EXPECT_EQ(fixture.at("weight_decay").get<double>(), settings.weight_decay);
  EXPECT_EQ(fixture.at("discount_factor").get<double>(), settings.discount_factor);
  ASSERT_TRUE(settings.grad_norm_clipping.has_value());
  EXPECT_EQ(fixture.at("grad_norm_clipping").get<double>(), *settings.grad_norm_clipping);
  EXPECT_EQ(fixture.at("use_double_dqn").get<bool>(), settings.use_double_dqn);
  DqnAgent agent(settings);

  // Both sides started from our initial weights: a difference here is a change of the initialisation
  // (or of LibTorch's generator), not of the update.
  const std::map<std::string, TensorSums> initial = SumsOf(agent.OnlineParameters());
  std::string names_ours, names_theirs;
  for (const auto& [name, sums] : initial) names_ours += name + " ";
  for (const auto& [name, sum] : fixture.at("initial_parameter_sums").items()) names_theirs += name + " ";
  ASSERT_EQ(names_ours, names_theirs) << "our tensors and the fixture's";
  const std::string initial_differing =
      SumsOutsideTolerance(initial, fixture.at("initial_parameter_sums"), nlohmann::json());
  ASSERT_TRUE(initial_differing.empty()) << "our initial weights are not the ones the fixture was made from "
                                            "(the initialisation or LibTorch's generator changed?):"
                                         << initial_differing;

  SeededBatchSpec spec;
  spec.batch_count = static_cast<int>(fixture.at("steps").size());
  spec.batch_size = fixture.at("batch_size").get<int>();
  spec.seed = fixture.at("batch_seed").get<std::uint64_t>();
  spec.num_actions = agent.num_actions();
  const std::vector<TransitionBatch> batches = SeededTrainBatches(spec);
  for (int step = 0; step < spec.batch_count; ++step) {
    const nlohmann::json& theirs = fixture.at("steps").at(step);
    const TrainStepStats stats = agent.TrainStep(batches[step]);
    EXPECT_LE(Relative(stats.loss, theirs.at("loss").get<double>()), kRelativeTolerance)
        << "step " << step + 1 << ": our loss " << stats.loss << ", theirs " << theirs.at("loss").get<double>();
    EXPECT_LE(Relative(stats.grad_norm, theirs.at("grad_norm").get<double>()), kRelativeTolerance)
        << "step " << step + 1 << ": our gradient norm " << stats.grad_norm << ", theirs "
        << theirs.at("grad_norm").get<double>();
    const std::string differing = SumsOutsideTolerance(SumsOf(agent.OnlineParameters()), theirs.at("parameter_sums"),
                                                       theirs.at("parameter_abs_sums"));
    EXPECT_TRUE(differing.empty()) << "step " << step + 1 << ": tensors whose sums differ from theirs:" << differing;
  }
}

}  // namespace
}  // namespace sam::learner
