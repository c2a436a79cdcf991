// TorchScript export of a QNetwork and loading of the exported file. The C++ frontend has no
// tracer, so the exported module is a torch::jit::Module whose parameters are copies of the
// network's and whose forward is TorchScript source generated from the same NetworkShape.
#include "learner/q_networks/torchscript_policy.h"

#include <torch/script.h>

#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "learner/q_networks/device.h"
#include "learner/q_networks/networks.h"
#include "server/files/atomic_file.h"

namespace sam::learner {
namespace {

std::string ParameterName(const std::string& dotted) {
  std::string name = dotted;
  for (char& c : name)
    if (c == '.') c = '_';
  return name;
}

// A BasicBlock whose parameters start with `block` ("self.resnet18_layer1_0_"), in place on x.
void BasicBlockSource(std::ostringstream& code, const std::string& block, bool downsample) {
  code << "    out = torch.relu(torch.conv2d(x, " << block << "conv1_weight, None, [1, 1], [1, 1]))\n";
  code << "    out = torch.conv2d(out, " << block << "conv2_weight, None, [1, 1], [1, 1])\n";
  if (downsample) {
    code << "    x = torch.relu(out + torch.conv2d(x, " << block << "downsample_0_weight, None, [1, 1], [0, 0]))\n";
  } else {
    code << "    x = torch.relu(out + x)\n";
  }
}

constexpr const char* kUpsampleTwice = "torch.upsample_bilinear2d(x, [x.size(2) * 2, x.size(3) * 2], True)";

std::string ResNetForwardSource(const NetworkShape& shape) {
  std::ostringstream code;
  code << "def forward(self, x):\n";
  code << "    x = torch.relu(torch.conv2d(x, self.resnet18_conv1_weight, None, [2, 2], [3, 3]))\n";
  code << "    x = torch.max_pool2d(x, [3, 3], [2, 2], [1, 1])\n";
  int channels = shape.stem_channels;
  for (int s = 0; s < 4; ++s) {
    for (int b = 0; b < 2; ++b) {
      const std::string block = "self.resnet18_layer" + std::to_string(s + 1) + "_" + std::to_string(b) + "_";
      BasicBlockSource(code, block, b == 0 && channels != shape.stage_channels[s]);
      channels = shape.stage_channels[s];
    }
  }
  if (shape.head == NetworkHead::kSteering) {
    code << "    x = torch.flatten(torch.adaptive_avg_pool2d(x, [1, 1]), 1)\n";
    code << "    return torch.linear(x, self.resnet18_fc_weight, self.resnet18_fc_bias)\n";
  } else {
    code << "    x = torch.relu(torch.conv2d(x, self.conv1_weight, self.conv1_bias, [1, 1], [0, 0]))\n";
    code << "    x = " << kUpsampleTwice << "\n";
    code << "    x = torch.relu(torch.conv2d(x, self.conv2_weight, self.conv2_bias, [1, 1], [0, 0]))\n";
    code << "    x = " << kUpsampleTwice << "\n";
    code << "    return torch.conv2d(x, self.conv3_weight, self.conv3_bias, [1, 1], [0, 0])\n";
  }
  return code.str();
}

std::string UNetForwardSource(const NetworkShape& shape) {
  std::ostringstream code;
  code << "def forward(self, x):\n";
  for (int s = 1; s <= 4; ++s) {
    const std::string stage = "self.encoder" + std::to_string(s) + "_";
    code << "    x = torch.relu(torch.conv2d(x, " << stage << "down_weight, " << stage
         << "down_bias, [2, 2], [1, 1]))\n";
    for (int b = 0; b < QNetworkImpl::kUNetBlocks[s - 1]; ++b) {
      BasicBlockSource(code, stage + "block" + std::to_string(b) + "_", false);
    }
    code << "    skip" << s << " = x\n";
  }
  if (shape.head == NetworkHead::kSteering) {
    code << "    x = torch.flatten(torch.adaptive_avg_pool2d(x, [1, 1]), 1)\n";
    code << "    return torch.linear(x, self.fc_weight, self.fc_bias)\n";
    return code.str();
  }
  for (int d = 3; d >= 1; --d) {
    const std::string decoder = "self.decoder" + std::to_string(d) + "_";
    const char* padding = d == 1 ? "[0, 0]" : "[1, 1]";
    code << "    x = torch.relu(torch.conv2d(torch.cat([" << kUpsampleTwice << ", skip" << d << "], 1), " << decoder
         << "weight, " << decoder << "bias, [1, 1], " << padding << "))\n";
  }
  code << "    x = torch.conv2d(x, self.output_weight, self.output_bias, [1, 1], [0, 0])\n";
  code << "    return " << kUpsampleTwice << "\n";
  return code.str();
}

std::string ForwardSource(const NetworkShape& shape) {
  return shape.topology == NetworkTopology::kUNet ? UNetForwardSource(shape) : ResNetForwardSource(shape);
}

}  // namespace

void ExportTorchScript(QNetwork& network, const std::string& path) {
  torch::jit::Module module("SpatialActionMapsPolicy");
  for (const auto& item : network->named_parameters()) {
    module.register_parameter(ParameterName(item.key()), item.value().detach().to(torch::kCPU).contiguous().clone(),
                              false);
  }
  const NetworkShape& shape = network->shape();
  module.register_attribute("num_input_channels", c10::IntType::get(), shape.input_channels);
  module.register_attribute("num_outputs", c10::IntType::get(), shape.num_outputs);
  module.register_attribute("dense_action_map", c10::BoolType::get(), shape.head == NetworkHead::kDenseActionMap);
  module.define(ForwardSource(shape));
  module.eval();
  std::ostringstream bytes;
  module.save(bytes);
  files::WriteFileAtomically(path, bytes.str());
}

NamedParameter CopyParameter(const std::string& name, const torch::Tensor& tensor) {
  torch::NoGradGuard no_grad;
  const torch::Tensor values = tensor.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  return {name, values.sizes().vec(),
          std::vector<float>(values.data_ptr<float>(), values.data_ptr<float>() + values.numel())};
}

class TorchScriptPolicy::Impl {
 public:
  torch::jit::Module module;
  torch::Device device{torch::kCPU};
};

TorchScriptPolicy::TorchScriptPolicy(const std::string& path, int channels, int height, int width,
                                     const std::string& device)
    : impl_(std::make_unique<Impl>()), channels_(channels), height_(height), width_(width) {
  impl_->device = ResolveDevice(device);
  // Our words first; LibTorch's own message (a C++ stack of its internals) only as a last line.
  std::error_code ignored;
  if (!std::filesystem::exists(path, ignored)) {
    throw std::invalid_argument("model '" + path +
                                "' does not exist; give the policy.pt that sam_learner wrote "
                                "in its run folder (runs/<run>/policy.pt)");
  }
  if (std::filesystem::is_directory(path, ignored)) {
    throw std::invalid_argument("model '" + path + "' is a folder; give the policy.pt file inside it");
  }
  try {
    impl_->module = torch::jit::load(path, impl_->device);
  } catch (const c10::Error& error) {
    std::string detail = error.what_without_backtrace();
    detail = detail.substr(0, detail.find('\n'));
    throw std::invalid_argument("model '" + path +
                                "' is not a TorchScript policy (a policy.pt written by "
                                "sam_learner, or any torch.jit module mapping 1xCxHxW states to Q values): " +
                                detail);
  }
  impl_->module.eval();
  // One forward on zeros tells the number of actions (pixels or commands).
  std::vector<float> zeros(static_cast<std::size_t>(channels) * height * width, 0.0f);
  torch::NoGradGuard no_grad;
  auto input = torch::from_blob(zeros.data(), {1, channels, height, width}, torch::kFloat32).to(impl_->device);
  torch::Tensor output;
  try {
    output = impl_->module.forward({input}).toTensor();
  } catch (const c10::Error& error) {
    throw std::runtime_error("TorchScript policy '" + path + "' does not accept " + std::to_string(channels) + "x" +
                             std::to_string(height) + "x" + std::to_string(width) +
                             " observations: " + error.what_without_backtrace());
  }
  num_actions_ = static_cast<int>(output.numel());
}

TorchScriptPolicy::~TorchScriptPolicy() = default;

std::vector<float> TorchScriptPolicy::QValues(const float* states, int count) {
  torch::NoGradGuard no_grad;
  auto input = torch::from_blob(const_cast<float*>(states), {count, channels_, height_, width_}, torch::kFloat32)
                   .to(impl_->device);
  torch::Tensor output = impl_->module.forward({input}).toTensor().reshape({count, -1}).to(torch::kCPU).contiguous();
  return std::vector<float>(output.data_ptr<float>(), output.data_ptr<float>() + output.numel());
}

std::vector<NamedParameter> TorchScriptPolicy::Parameters() const {
  std::vector<NamedParameter> parameters;
  for (const auto& item : impl_->module.named_parameters()) parameters.push_back(CopyParameter(item.name, item.value));
  return parameters;
}

}  // namespace sam::learner
