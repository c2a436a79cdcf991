// The double-DQN learner (docs/LEARNER.md, "What a run does"): online and target Q-networks, SGD with momentum and
// weight decay (the paper's), Adam or AdamW, gradient-norm clipping, one update per call. No LibTorch types in this
// header.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "learner/config/network_shape.h"
#include "learner/q_networks/named_parameter.h"
#include "learner/q_networks/q_function.h"
#include "learner/replay/replay_buffer.h"

namespace sam::learner {

enum class OptimizerKind {
  kSgd,    // the paper's: momentum, L2 weight decay
  kAdam,   // betas 0.9 / 0.999, L2 weight decay inside the adaptive step; the learning rate is the same key
  kAdamW,  // Adam with decoupled weight decay: each step scales the weights by (1 - learning_rate * weight_decay)
};

// How the networks hold their activations and 4-D weights. Channels-last lets oneDNN pick its
// blocked convolutions: about 1.8x faster training steps on one CPU core for `unet`, the same values
// up to float rounding (so not bit-identical to the authors' trainer, which is contiguous).
enum class MemoryFormat {
  kContiguous,    // NCHW, the authors'
  kChannelsLast,  // NHWC strides
};

struct DqnSettings {
  NetworkShape network;
  OptimizerKind optimizer = OptimizerKind::kSgd;
  MemoryFormat memory_format = MemoryFormat::kContiguous;
  int height = 96;
  int width = 96;
  double learning_rate = 0.01;
  double momentum = 0.9;
  double weight_decay = 1e-4;
  double discount_factor = 0.99;
  std::optional<double> grad_norm_clipping = 10.0;
  bool use_double_dqn = true;
  std::uint64_t init_seed = 0;  // network initialisation
  std::string device = "auto";  // "auto", "cpu", "cuda"
};

struct TrainStepStats {
  double loss = 0.0;
  double td_error_mean = 0.0;
  double q_min = 0.0;
  double q_max = 0.0;
  double grad_norm = 0.0;  // before clipping
};

class DqnAgent : public QFunction {
 public:
  explicit DqnAgent(const DqnSettings& settings);
  ~DqnAgent() override;
  DqnAgent(const DqnAgent&) = delete;
  DqnAgent& operator=(const DqnAgent&) = delete;

  // Online network, no gradient: count * num_actions() values.
  std::vector<float> QValues(const float* states, int count) override;
  int num_actions() const override { return num_actions_; }

  // One gradient step on a minibatch.
  TrainStepStats TrainStep(const TransitionBatch& batch);
  void CopyOnlineToTarget();

  // Online net, target net and optimizer state as three files in `directory`.
  void Save(const std::string& directory) const;
  void Load(const std::string& directory);
  void ExportPolicy(const std::string& path) const;  // TorchScript, see networks.h

  // The online network's parameters in registration order (what the optimizer updates).
  std::vector<NamedParameter> OnlineParameters() const;
  std::int64_t parameter_count() const;
  std::string device_name() const;
  const DqnSettings& settings() const { return settings_; }

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
  DqnSettings settings_;
  int num_actions_ = 0;
};

}  // namespace sam::learner
