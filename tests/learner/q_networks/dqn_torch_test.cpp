// The double-DQN objective, the networks and the TorchScript export, on hand-built numbers.
#include <gtest/gtest.h>
#include <torch/script.h>
#include <torch/torch.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "learner/q_networks/dqn_agent.h"
#include "learner/q_networks/dqn_math.h"
#include "learner/q_networks/networks.h"
#include "learner/q_networks/torchscript_policy.h"

namespace sam::learner {
namespace {

TEST(DqnTargets, DoubleDqnUsesOnlineArgmaxAndTargetValue) {
  // Two transitions, three actions. Online picks action 2 in row 0 and action 0 in row 1;
  // the target network's values at those actions are 5 and 7 (not its own maxima 9 and 8).
  const auto q_online_next = torch::tensor({{0.0f, 1.0f, 3.0f}, {4.0f, 2.0f, 1.0f}});
  const auto q_target_next = torch::tensor({{9.0f, 1.0f, 5.0f}, {7.0f, 8.0f, 0.0f}});
  const auto rewards = torch::tensor({1.0f, -0.25f});
  const auto ministeps = torch::tensor({2.0f, 0.5f});
  const auto nonterminal = torch::tensor({1.0f, 1.0f});
  const auto targets = DqnTargets(rewards, ministeps, nonterminal, q_online_next, q_target_next, 0.99, true);
  EXPECT_NEAR(targets[0].item<double>(), 1.0 + std::pow(0.99, 2.0) * 5.0, 1e-5);
  EXPECT_NEAR(targets[1].item<double>(), -0.25 + std::pow(0.99, 0.5) * 7.0, 1e-5);
}

TEST(DqnTargets, PlainDqnUsesTargetMaximum) {
  const auto q_online_next = torch::tensor({{0.0f, 1.0f, 3.0f}});
  const auto q_target_next = torch::tensor({{9.0f, 1.0f, 5.0f}});
  const auto targets = DqnTargets(torch::tensor({0.5f}), torch::tensor({1.0f}), torch::tensor({1.0f}),
                                  q_online_next, q_target_next, 0.9, false);
  EXPECT_NEAR(targets[0].item<double>(), 0.5 + 0.9 * 9.0, 1e-5);
}

TEST(DqnTargets, TerminalTransitionsUseNoBootstrap) {
  const auto q_next = torch::tensor({{100.0f, 200.0f}, {100.0f, 200.0f}});
  const auto targets = DqnTargets(torch::tensor({2.0f, 3.0f}), torch::tensor({1.0f, 1.0f}),
                                  torch::tensor({0.0f, 1.0f}), q_next, q_next, 0.99, true);
  EXPECT_FLOAT_EQ(targets[0].item<float>(), 2.0f);
  EXPECT_NEAR(targets[1].item<double>(), 3.0 + 0.99 * 200.0, 1e-3);
}

TEST(ChosenActionLoss, HuberOnChosenPixelOnly) {
  // A 2x(4x4) "Q map": only the chosen pixel of each row may receive gradient.
  auto q = torch::zeros({2, 16}, torch::requires_grad());
  const auto actions = torch::tensor({5, 11}, torch::kInt64);
  const auto targets = torch::tensor({0.5f, 3.0f});
  auto loss = ChosenActionLoss(q, actions, targets);
  // Huber: 0.5*0.5^2 = 0.125 (quadratic part), |3| - 0.5 = 2.5 (linear part); mean over 2.
  EXPECT_NEAR(loss.item<double>(), (0.125 + 2.5) / 2.0, 1e-6);
  loss.backward();
  const auto grad = q.grad();
  for (int row = 0; row < 2; ++row) {
    for (int a = 0; a < 16; ++a) {
      const float g = grad[row][a].item<float>();
      if (a == actions[row].item<int64_t>()) {
        EXPECT_NE(g, 0.0f);
      } else {
        EXPECT_EQ(g, 0.0f) << "row " << row << " action " << a;
      }
    }
  }
  EXPECT_NEAR(grad[0][5].item<double>(), -0.5 / 2.0, 1e-6);   // d/dq of 0.5(q-0.5)^2, averaged
  EXPECT_NEAR(grad[1][11].item<double>(), -1.0 / 2.0, 1e-6);  // linear part slope -1, averaged
}

TEST(QNetwork, PaperNetworkShapes) {
  torch::NoGradGuard no_grad;
  QNetwork dense(MakeNetworkShape("paper", NetworkHead::kDenseActionMap, 4, 1));
  EXPECT_EQ(dense->forward(torch::zeros({2, 4, 96, 96})).sizes(), (std::vector<int64_t>{2, 1, 96, 96}));
  QNetwork steering(MakeNetworkShape("paper", NetworkHead::kSteering, 6, 18));
  EXPECT_EQ(steering->forward(torch::zeros({1, 6, 96, 96})).sizes(), (std::vector<int64_t>{1, 18}));
  // ResNet-18 trunk without BatchNorm: 11,166,912 conv weights for 3 input channels (torchvision's
  // 11,689,512 minus fc and BN); here 4 input channels (+64*49) and the 1x1 head with biases.
  int64_t trunk = 0;
  for (const auto& p : dense->named_parameters()) {
    if (p.key().rfind("resnet18.", 0) == 0) trunk += p.value().numel();
  }
  EXPECT_EQ(trunk, 11166912 + 64 * 49);
  const auto names = dense->named_parameters().keys();
  EXPECT_NE(std::find(names.begin(), names.end(), "resnet18.layer2.0.downsample.0.weight"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "resnet18.layer1.0.downsample.0.weight"), names.end());
}

TEST(QNetwork, KaimingFanOutInitialisation) {
  torch::manual_seed(3);
  QNetwork net(MakeNetworkShape("paper", NetworkHead::kDenseActionMap, 4, 1));
  // kaiming_normal_ fan_out ReLU: std = sqrt(2 / (out_channels * k * k)).
  for (const auto& p : net->named_parameters()) {
    if (p.key() == "resnet18.layer4.1.conv2.weight") {
      const double expected = std::sqrt(2.0 / (512 * 9));
      EXPECT_NEAR(p.value().std().item<double>(), expected, expected * 0.02);
    }
  }
}

TEST(TorchScriptExport, ReloadsAndGivesTheSameQMap) {
  for (NetworkHead head : {NetworkHead::kDenseActionMap, NetworkHead::kSteering}) {
    torch::manual_seed(7);
    const int channels = head == NetworkHead::kSteering ? 6 : 4;
    QNetwork net(MakeNetworkShape("small", head, channels, head == NetworkHead::kSteering ? 18 : 1));
    const auto path = (std::filesystem::temp_directory_path() /
                       ("sam_policy_test_" + std::to_string(static_cast<int>(head)) + ".pt")).string();
    ExportTorchScript(net, path);
    auto loaded = torch::jit::load(path);
    torch::NoGradGuard no_grad;
    const auto input = torch::rand({3, channels, 96, 96});
    const auto expected = net->forward(input);
    const auto actual = loaded.forward({input}).toTensor();
    ASSERT_EQ(actual.sizes(), expected.sizes());
    EXPECT_TRUE(torch::allclose(actual, expected, 1e-5, 1e-6));
    EXPECT_EQ(loaded.attr("num_input_channels").toInt(), channels);

    TorchScriptPolicy policy(path, channels, 96, 96, "cpu");
    EXPECT_EQ(policy.num_actions(), head == NetworkHead::kSteering ? 18 : 96 * 96);
    const auto contiguous = input.contiguous();
    const auto q = policy.QValues(contiguous.data_ptr<float>(), 3);
    const auto flat = expected.reshape({-1});
    ASSERT_EQ(q.size(), static_cast<size_t>(flat.numel()));
    for (int i = 0; i < flat.numel(); i += 97) EXPECT_NEAR(q[i], flat[i].item<float>(), 1e-5);
    std::filesystem::remove(path);
  }
}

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
