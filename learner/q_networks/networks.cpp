#include "learner/q_networks/networks.h"

namespace sam::learner {
namespace {

torch::nn::Conv2d Conv(int in, int out, int kernel, int stride, int padding, bool bias) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel).stride(stride).padding(padding).bias(bias));
}

// Bilinear, corners aligned, as the authors' head upsamples.
torch::Tensor UpsampleTwice(const torch::Tensor& x) {
  namespace F = torch::nn::functional;
  return F::interpolate(x, F::InterpolateFuncOptions()
                               .scale_factor(std::vector<double>{2.0, 2.0})
                               .mode(torch::kBilinear)
                               .align_corners(true));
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

EncoderStageImpl::EncoderStageImpl(int in_channels, int channels, int blocks) {
  down_ = register_module("down", Conv(in_channels, channels, 3, 2, 1, true));
  for (int b = 0; b < blocks; ++b) {
    blocks_.push_back(register_module("block" + std::to_string(b), BasicBlock(channels, channels)));
  }
}

torch::Tensor EncoderStageImpl::forward(const torch::Tensor& x) {
  torch::Tensor out = torch::relu(down_->forward(x));
  for (auto& block : blocks_) out = block->forward(out);
  return out;
}

QNetworkImpl::QNetworkImpl(const NetworkShape& shape) : shape_(shape) {
  if (shape.topology == NetworkTopology::kUNet) {
    BuildUNet();
  } else {
    BuildResNet();
  }
}

void QNetworkImpl::BuildUNet() {
  const std::array<int, 4>& c = shape_.unet_channels;
  int channels = shape_.input_channels;
  for (int s = 0; s < 4; ++s) {
    encoders_[s] = register_module("encoder" + std::to_string(s + 1), EncoderStage(channels, c[s], kUNetBlocks[s]));
    channels = c[s];
  }
  // Kaiming-normal (fan-out, ReLU) for the encoder, as for the ResNet trunk; the decoder keeps
  // LibTorch's default initialisation, as the paper's head does.
  for (auto& module : modules(/*include_self=*/false)) {
    if (auto* conv = module->as<torch::nn::Conv2d>()) {
      torch::nn::init::kaiming_normal_(conv->weight, 0.0, torch::kFanOut, torch::kReLU);
    }
  }
  if (shape_.head == NetworkHead::kSteering) {
    fc_ = register_module("fc", torch::nn::Linear(c[3], shape_.num_outputs));
    return;
  }
  // decoder3 at 12x12 and decoder2 at 24x24 are 3x3; decoder1 at 48x48 is 1x1, which keeps the
  // full-size stage cheap.
  decoders_[0] = register_module("decoder3", Conv(c[3] + c[2], c[2], 3, 1, 1, true));
  decoders_[1] = register_module("decoder2", Conv(c[2] + c[1], c[1], 3, 1, 1, true));
  decoders_[2] = register_module("decoder1", Conv(c[1] + c[0], c[0], 1, 1, 0, true));
  output_ = register_module("output", Conv(c[0], shape_.num_outputs, 1, 1, 0, true));
}

void QNetworkImpl::BuildResNet() {
  const NetworkShape& shape = shape_;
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
  return shape_.topology == NetworkTopology::kUNet ? ForwardUNet(input) : ForwardResNet(input);
}

torch::Tensor QNetworkImpl::ForwardUNet(const torch::Tensor& input) {
  std::array<torch::Tensor, 4> skips;
  torch::Tensor x = input;
  for (int s = 0; s < 4; ++s) skips[s] = x = encoders_[s]->forward(x);
  if (shape_.head == NetworkHead::kSteering) {
    x = torch::nn::functional::adaptive_avg_pool2d(x, torch::nn::functional::AdaptiveAvgPool2dFuncOptions({1, 1}));
    return fc_->forward(torch::flatten(x, 1));
  }
  for (int d = 0; d < 3; ++d) {
    x = torch::relu(decoders_[d]->forward(torch::cat({UpsampleTwice(x), skips[2 - d]}, 1)));
  }
  return UpsampleTwice(output_->forward(x));
}

torch::Tensor QNetworkImpl::ForwardResNet(const torch::Tensor& input) {
  namespace F = torch::nn::functional;
  torch::Tensor x = torch::relu(stem_->forward(input));
  x = F::max_pool2d(x, F::MaxPool2dFuncOptions(3).stride(2).padding(1));
  for (auto& stage : stages_) x = stage->forward(x);
  if (shape_.head == NetworkHead::kSteering) {
    x = F::adaptive_avg_pool2d(x, F::AdaptiveAvgPool2dFuncOptions({1, 1}));
    return fc_->forward(torch::flatten(x, 1));
  }
  x = torch::relu(head1_->forward(x));
  x = UpsampleTwice(x);
  x = torch::relu(head2_->forward(x));
  x = UpsampleTwice(x);
  return head3_->forward(x);
}

}  // namespace sam::learner
