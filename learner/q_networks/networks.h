// LibTorch Q-networks built from a NetworkShape. Include only from the few translation units
// that need LibTorch (networks.cpp, dqn_agent.cpp, torchscript_policy.cpp and torch tests).
//
// Parameter names follow the authors' PyTorch modules ("resnet18.layer2.0.downsample.0.weight",
// "conv1.bias"), so state dicts line up with theirs.
#pragma once

#include <torch/torch.h>

#include <string>

#include "learner/config/network_shape.h"

namespace sam::learner {

class BasicBlockImpl : public torch::nn::Module {
 public:
  BasicBlockImpl(int in_channels, int channels);
  torch::Tensor forward(const torch::Tensor& x);
  bool has_downsample() const { return !downsample_.is_empty(); }

 private:
  torch::nn::Conv2d conv1_{nullptr}, conv2_{nullptr};
  torch::nn::Sequential downsample_{nullptr};
};
TORCH_MODULE(BasicBlock);

class QNetworkImpl : public torch::nn::Module {
 public:
  explicit QNetworkImpl(const NetworkShape& shape);
  // Dense: (N, num_outputs, H, W); steering: (N, num_outputs).
  torch::Tensor forward(const torch::Tensor& x);
  const NetworkShape& shape() const { return shape_; }

 private:
  NetworkShape shape_;
  std::shared_ptr<torch::nn::Module> trunk_;  // "resnet18"
  torch::nn::Conv2d stem_{nullptr};
  std::array<torch::nn::Sequential, 4> stages_;
  torch::nn::Linear fc_{nullptr};
  torch::nn::Conv2d head1_{nullptr}, head2_{nullptr}, head3_{nullptr};
};
TORCH_MODULE(QNetwork);

// Writes a TorchScript module whose forward(x) equals network->forward(x), loadable by
// torch::jit::load and Python's torch.jit.load. Written with files::WriteFileAtomically.
void ExportTorchScript(QNetwork& network, const std::string& path);

}  // namespace sam::learner
