#include "learner/q_networks/networks.h"

namespace sam::learner {
namespace {

torch::nn::Conv2d Conv(int in, int out, int kernel, int stride, int padding, bool bias) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel).stride(stride).padding(padding).bias(bias));
}

}  // namespace

BasicBlockImpl::BasicBlockImpl(int in_channels, int channels) {
  conv1_ = register_module("conv1", Conv(in_channels, channels, 3, 1, 1, false));
  conv2_ = register_module("conv2", Conv(channels, channels, 3, 1, 1, false));
  if (in_channels != channels) {
    downsample_ = register_module("downsample", torch::nn::Sequential(Conv(in_channels, channels, 1, 1, 0, false)));
  }
}

torch::Tensor BasicBlockImpl::forward(const torch::Tensor& x) {
  torch::Tensor out = torch::relu(conv1_->forward(x));
  out = conv2_->forward(out);
  torch::Tensor identity = downsample_.is_empty() ? x : downsample_->forward(x);
  return torch::relu(out + identity);
}

QNetworkImpl::QNetworkImpl(const NetworkShape& shape) : shape_(shape) {
  trunk_ = register_module("resnet18", std::make_shared<torch::nn::Module>());
  stem_ = trunk_->register_module("conv1", Conv(shape.input_channels, shape.stem_channels, 7, 2, 3, false));
  int channels = shape.stem_channels;
  for (int s = 0; s < 4; ++s) {
    torch::nn::Sequential stage;
    stage->push_back(BasicBlock(channels, shape.stage_channels[s]));
    stage->push_back(BasicBlock(shape.stage_channels[s], shape.stage_channels[s]));
    channels = shape.stage_channels[s];
    stages_[s] = trunk_->register_module("layer" + std::to_string(s + 1), stage);
  }
  // Kaiming-normal (fan-out, ReLU) for every trunk convolution, as the authors' ResNet does.
  for (auto& module : trunk_->modules(/*include_self=*/false)) {
    if (auto* conv = module->as<torch::nn::Conv2d>()) {
      torch::nn::init::kaiming_normal_(conv->weight, 0.0, torch::kFanOut, torch::kReLU);
    }
  }
  if (shape.head == NetworkHead::kSteering) {
    fc_ = trunk_->register_module("fc", torch::nn::Linear(channels, shape.num_outputs));
  } else {
    head1_ = register_module("conv1", Conv(channels, shape.head_channels[0], 1, 1, 0, true));
    head2_ = register_module("conv2", Conv(shape.head_channels[0], shape.head_channels[1], 1, 1, 0, true));
    head3_ = register_module("conv3", Conv(shape.head_channels[1], shape.num_outputs, 1, 1, 0, true));
  }
}

torch::Tensor QNetworkImpl::forward(const torch::Tensor& input) {
  namespace F = torch::nn::functional;
  torch::Tensor x = torch::relu(stem_->forward(input));
  x = F::max_pool2d(x, F::MaxPool2dFuncOptions(3).stride(2).padding(1));
  for (auto& stage : stages_) x = stage->forward(x);
  if (shape_.head == NetworkHead::kSteering) {
    x = F::adaptive_avg_pool2d(x, F::AdaptiveAvgPool2dFuncOptions({1, 1}));
    return fc_->forward(torch::flatten(x, 1));
  }
  const auto upsample = F::InterpolateFuncOptions()
                            .scale_factor(std::vector<double>{2.0, 2.0})
                            .mode(torch::kBilinear)
                            .align_corners(true);
  x = torch::relu(head1_->forward(x));
  x = F::interpolate(x, upsample);
  x = torch::relu(head2_->forward(x));
  x = F::interpolate(x, upsample);
  return head3_->forward(x);
}

}  // namespace sam::learner
