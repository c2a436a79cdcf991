// The double-DQN objective on hand-built numbers.
#include "learner/q_networks/dqn_math.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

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
  const auto targets = DqnTargets(torch::tensor({0.5f}), torch::tensor({1.0f}), torch::tensor({1.0f}), q_online_next,
                                  q_target_next, 0.9, false);
  EXPECT_NEAR(targets[0].item<double>(), 0.5 + 0.9 * 9.0, 1e-5);
}

TEST(DqnTargets, TerminalTransitionsUseNoBootstrap) {
  const auto q_next = torch::tensor({{100.0f, 200.0f}, {100.0f, 200.0f}});
  const auto targets = DqnTargets(torch::tensor({2.0f, 3.0f}), torch::tensor({1.0f, 1.0f}), torch::tensor({0.0f, 1.0f}),
                                  q_next, q_next, 0.99, true);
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

}  // namespace
}  // namespace sam::learner
