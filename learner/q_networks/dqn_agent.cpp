#include "learner/q_networks/dqn_agent.h"

#include <cassert>
#include <filesystem>
#include <stdexcept>

#include "learner/q_networks/device.h"
#include "learner/q_networks/dqn_math.h"
#include "learner/q_networks/networks.h"

namespace sam::learner {
namespace {

std::unique_ptr<torch::optim::Optimizer> MakeOptimizer(const DqnSettings& settings,
                                                       const std::vector<torch::Tensor>& parameters) {
  if (settings.optimizer == OptimizerKind::kAdam) {
    return std::make_unique<torch::optim::Adam>(
        parameters, torch::optim::AdamOptions(settings.learning_rate).weight_decay(settings.weight_decay));
  }
  if (settings.optimizer == OptimizerKind::kAdamW) {
    return std::make_unique<torch::optim::AdamW>(
        parameters, torch::optim::AdamWOptions(settings.learning_rate).weight_decay(settings.weight_decay));
  }
  return std::make_unique<torch::optim::SGD>(
      parameters,
      torch::optim::SGDOptions(settings.learning_rate).momentum(settings.momentum).weight_decay(settings.weight_decay));
}

torch::MemoryFormat TorchFormat(MemoryFormat format) {
  return format == MemoryFormat::kChannelsLast ? torch::MemoryFormat::ChannelsLast : torch::MemoryFormat::Contiguous;
}

// Re-strides every 4-D parameter in place (same tensors, so the optimizer keeps them).
void UseMemoryFormat(torch::nn::Module& network, MemoryFormat format) {
  torch::NoGradGuard no_grad;
  for (auto& parameter : network.parameters()) {
    if (parameter.dim() == 4) parameter.set_data(parameter.data().contiguous(TorchFormat(format)));
  }
}

}  // namespace

class DqnAgent::Impl {
 public:
  Impl(const DqnSettings& settings)
      : device(ResolveDevice(settings.device)),
        online((torch::manual_seed(settings.init_seed), QNetwork(settings.network))),
        target(QNetwork(settings.network)),
        optimizer(MakeOptimizer(settings, online->parameters())) {
    online->to(device);
    target->to(device);
    UseMemoryFormat(*online, settings.memory_format);
    UseMemoryFormat(*target, settings.memory_format);
    CopyOnlineToTarget();
    target->eval();
  }

  void CopyOnlineToTarget() {
    torch::NoGradGuard no_grad;
    auto source = online->named_parameters();
    auto destination = target->named_parameters();
    for (const auto& item : source) destination[item.key()].copy_(item.value());
  }

  torch::Tensor Input(const float* data, int count, const DqnSettings& settings) const {
    return torch::from_blob(const_cast<float*>(data),
                            {count, settings.network.input_channels, settings.height, settings.width}, torch::kFloat32)
        .to(device)
        .contiguous(TorchFormat(settings.memory_format));
  }

  torch::Device device;
  QNetwork online;
  QNetwork target;
  std::unique_ptr<torch::optim::Optimizer> optimizer;
};

DqnAgent::DqnAgent(const DqnSettings& settings) : impl_(std::make_unique<Impl>(settings)), settings_(settings) {
  num_actions_ = settings.network.head == NetworkHead::kSteering
                     ? settings.network.num_outputs
                     : settings.network.num_outputs * settings.height * settings.width;
}

DqnAgent::~DqnAgent() = default;

std::vector<float> DqnAgent::QValues(const float* states, int count) {
  torch::NoGradGuard no_grad;
  torch::Tensor q = impl_->online->forward(impl_->Input(states, count, settings_)).reshape({count, -1});
  q = q.to(torch::kCPU).contiguous();
  return std::vector<float>(q.data_ptr<float>(), q.data_ptr<float>() + q.numel());
}

TrainStepStats DqnAgent::TrainStep(const TransitionBatch& batch) {
  assert(batch.size > 0 && batch.shape.channels == settings_.network.input_channels);
  const int n = batch.size;
  auto options = torch::TensorOptions().dtype(torch::kFloat32);
  torch::Tensor states = impl_->Input(batch.states.data(), n, settings_);
  torch::Tensor next_states = impl_->Input(batch.next_states.data(), n, settings_);
  torch::Tensor actions =
      torch::from_blob(const_cast<std::int64_t*>(batch.actions.data()), {n}, torch::kInt64).to(impl_->device);
  torch::Tensor rewards = torch::from_blob(const_cast<float*>(batch.rewards.data()), {n}, options).to(impl_->device);
  torch::Tensor ministeps =
      torch::from_blob(const_cast<float*>(batch.ministeps.data()), {n}, options).to(impl_->device);
  torch::Tensor nonterminal =
      torch::from_blob(const_cast<float*>(batch.nonterminal.data()), {n}, options).to(impl_->device);

  torch::Tensor targets;
  {
    torch::NoGradGuard no_grad;
    torch::Tensor q_target_next = impl_->target->forward(next_states).reshape({n, -1});
    torch::Tensor q_online_next =
        settings_.use_double_dqn ? impl_->online->forward(next_states).reshape({n, -1}) : q_target_next;
    targets = DqnTargets(rewards, ministeps, nonterminal, q_online_next, q_target_next, settings_.discount_factor,
                         settings_.use_double_dqn);
  }
  torch::Tensor q = impl_->online->forward(states).reshape({n, -1});
  torch::Tensor loss = ChosenActionLoss(q, actions, targets);
  impl_->optimizer->zero_grad();
  loss.backward();
  TrainStepStats stats;
  if (settings_.grad_norm_clipping) {
    stats.grad_norm = torch::nn::utils::clip_grad_norm_(impl_->online->parameters(), *settings_.grad_norm_clipping);
  } else {
    stats.grad_norm = torch::nn::utils::clip_grad_norm_(impl_->online->parameters(), 1e30);
  }
  impl_->optimizer->step();
  torch::NoGradGuard no_grad;
  torch::Tensor chosen = q.gather(1, actions.unsqueeze(1)).squeeze(1);
  stats.loss = loss.item<double>();
  stats.td_error_mean = (chosen - targets).abs().mean().item<double>();
  stats.q_min = q.min().item<double>();
  stats.q_max = q.max().item<double>();
  return stats;
}

void DqnAgent::CopyOnlineToTarget() { impl_->CopyOnlineToTarget(); }

void DqnAgent::Save(const std::string& directory) const {
  const std::filesystem::path dir(directory);
  torch::save(impl_->online, (dir / "online_network.pt").string());
  torch::save(impl_->target, (dir / "target_network.pt").string());
  torch::save(*impl_->optimizer, (dir / "optimizer.pt").string());
}

void DqnAgent::Load(const std::string& directory) {
  const std::filesystem::path dir(directory);
  try {
    torch::load(impl_->online, (dir / "online_network.pt").string(), impl_->device);
    torch::load(impl_->target, (dir / "target_network.pt").string(), impl_->device);
    torch::load(*impl_->optimizer, (dir / "optimizer.pt").string(), impl_->device);
    UseMemoryFormat(*impl_->online, settings_.memory_format);
    UseMemoryFormat(*impl_->target, settings_.memory_format);
  } catch (const c10::Error& error) {
    throw std::runtime_error("cannot load the networks and optimizer from '" + directory +
                             "' (a different network or config?): " + error.what_without_backtrace());
  }
}

void DqnAgent::ExportPolicy(const std::string& path) const { ExportTorchScript(impl_->online, path); }

std::vector<NamedParameter> DqnAgent::OnlineParameters() const {
  std::vector<NamedParameter> parameters;
  for (const auto& item : impl_->online->named_parameters())
    parameters.push_back(CopyParameter(item.key(), item.value()));
  return parameters;
}

std::int64_t DqnAgent::parameter_count() const {
  std::int64_t count = 0;
  for (const auto& p : impl_->online->parameters()) count += p.numel();
  return count;
}

std::string DqnAgent::device_name() const { return impl_->device.str(); }

}  // namespace sam::learner
