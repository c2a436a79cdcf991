#include "learner/q_networks/dqn_math.h"

namespace sam::learner {

torch::Tensor DqnTargets(const torch::Tensor& rewards, const torch::Tensor& ministeps, const torch::Tensor& nonterminal,
                         const torch::Tensor& q_online_next, const torch::Tensor& q_target_next, double discount_factor,
                         bool double_dqn) {
  torch::NoGradGuard no_grad;
  torch::Tensor next_values;
  if (double_dqn) {
    torch::Tensor best = q_online_next.argmax(1, /*keepdim=*/true);
    next_values = q_target_next.gather(1, best).squeeze(1);
  } else {
    next_values = std::get<0>(q_target_next.max(1));
  }
  torch::Tensor discount = torch::pow(torch::full_like(ministeps, discount_factor), ministeps);
  return rewards + torch::where(nonterminal > 0.5, discount * next_values, torch::zeros_like(next_values));
}

torch::Tensor ChosenActionLoss(const torch::Tensor& q, const torch::Tensor& actions, const torch::Tensor& targets) {
  torch::Tensor chosen = q.gather(1, actions.unsqueeze(1)).squeeze(1);
  return torch::nn::functional::smooth_l1_loss(chosen, targets.detach());
}

}  // namespace sam::learner
