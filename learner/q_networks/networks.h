// LibTorch Q-networks built from a NetworkShape. Include only from the few translation units
// that need LibTorch (networks.cpp, dqn_agent.cpp, torchscript_policy.cpp and torch tests).
//
// The ResNet topology's parameter names follow the authors' PyTorch modules
// ("resnet18.layer2.0.downsample.0.weight", "conv1.bias"), so state dicts line up with theirs.
// The U-Net's are its own ("encoder2.down.weight", "encoder2.block0.conv1.weight", "decoder3.weight").
#pragma once

#include <torch/torch.h>

#include <string>

#include "learner/config/network_shape.h"
#include "learner/q_networks/named_parameter.h"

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

// One stride-2 stage of the U-Net's encoder: a 3x3 stride-2 convolution (with bias, ReLU), then
// `blocks` BasicBlocks at the new size.
class EncoderStageImpl : public torch::nn::Module {
 public:
  EncoderStageImpl(int in_channels, int channels, int blocks);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  torch::nn::Conv2d down_{nullptr};
  std::vector<BasicBlock> blocks_;
};
TORCH_MODULE(EncoderStage);

class QNetworkImpl : public torch::nn::Module {
 public:
  explicit QNetworkImpl(const NetworkShape& shape);
  // Dense: (N, num_outputs, H, W); steering: (N, num_outputs).
  torch::Tensor forward(const torch::Tensor& x);
  const NetworkShape& shape() const { return shape_; }

  // The U-Net's BasicBlocks per encoder stage (48, 24, 12, 6).
  static constexpr std::array<int, 4> kUNetBlocks{0, 1, 1, 2};

 private:
  void BuildResNet();
  void BuildUNet();
  torch::Tensor ForwardResNet(const torch::Tensor& x);
  torch::Tensor ForwardUNet(const torch::Tensor& x);

  NetworkShape shape_;
  // kUNet
  std::array<EncoderStage, 4> encoders_{nullptr, nullptr, nullptr, nullptr};
  std::array<torch::nn::Conv2d, 3> decoders_{nullptr, nullptr, nullptr};  // to 12, 24 and 48
  torch::nn::Conv2d output_{nullptr};
  // kResNet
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

// A copy of `tensor` on the CPU, row-major float32, under `name`.
NamedParameter CopyParameter(const std::string& name, const torch::Tensor& tensor);

}  // namespace sam::learner
