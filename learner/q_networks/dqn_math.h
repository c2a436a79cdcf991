// The double-DQN objective (docs/LEARNER.md, "What a run does") as tensor functions, so tests can check them on
// hand-built numbers. LibTorch header: include only from torch translation units.
#pragma once

#include <torch/torch.h>

namespace sam::learner {

// r + discount^ministeps * Q_target(s', argmax_a Q_online(s', a)) for nonterminal transitions,
// r for terminal ones. With double_dqn false: r + discount^ministeps * max_a Q_target(s', a).
// q_*_next: (N, A); rewards, ministeps, nonterminal: (N,).
torch::Tensor DqnTargets(const torch::Tensor& rewards, const torch::Tensor& ministeps, const torch::Tensor& nonterminal,
                         const torch::Tensor& q_online_next, const torch::Tensor& q_target_next, double discount_factor,
                         bool double_dqn);

// Huber (smooth L1, beta 1) loss between Q(s, a) of the chosen actions and the targets,
// averaged over the batch. q: (N, A); actions: (N,) int64; targets: (N,) (not differentiated).
torch::Tensor ChosenActionLoss(const torch::Tensor& q, const torch::Tensor& actions, const torch::Tensor& targets);

}  // namespace sam::learner
