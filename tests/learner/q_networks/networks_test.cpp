// The paper's network: shapes, parameter count, initialisation; the U-Net's shapes, receptive
// field and parameter names.
#include "learner/q_networks/networks.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>

namespace sam::learner {
namespace {

TEST(QNetwork, PaperNetworkShapes) {
  torch::NoGradGuard no_grad;
  QNetwork dense(MakeNetworkShape("paper", NetworkHead::kDenseActionMap, 4, 1));
  EXPECT_EQ(dense->forward(torch::zeros({2, 4, 96, 96})).sizes(), (std::vector<int64_t>{2, 1, 96, 96}));
  QNetwork steering(MakeNetworkShape("paper", NetworkHead::kSteering, 6, 18));
  EXPECT_EQ(steering->forward(torch::zeros({1, 6, 96, 96})).sizes(), (std::vector<int64_t>{1, 18}));
  // ResNet-18 trunk without BatchNorm: 11,166,912 conv weights for 3 input channels (torchvision's
  // 11,689,512 minus fc and BN); here 4 input channels (+64*49) and the 1x1 head with biases.
  int64_t trunk = 0;
  for (const auto& p : dense->named_parameters()) {
    if (p.key().rfind("resnet18.", 0) == 0) trunk += p.value().numel();
  }
  EXPECT_EQ(trunk, 11166912 + 64 * 49);
  const auto names = dense->named_parameters().keys();
  EXPECT_NE(std::find(names.begin(), names.end(), "resnet18.layer2.0.downsample.0.weight"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "resnet18.layer1.0.downsample.0.weight"), names.end());
}

TEST(QNetwork, KaimingFanOutInitialisation) {
  torch::manual_seed(3);
  QNetwork net(MakeNetworkShape("paper", NetworkHead::kDenseActionMap, 4, 1));
  // kaiming_normal_ fan_out ReLU: std = sqrt(2 / (out_channels * k * k)).
  for (const auto& p : net->named_parameters()) {
    if (p.key() == "resnet18.layer4.1.conv2.weight") {
      const double expected = std::sqrt(2.0 / (512 * 9));
      EXPECT_NEAR(p.value().std().item<double>(), expected, expected * 0.02);
    }
  }
}

TEST(QNetwork, TheUNetMapsEveryPixelToAQValueAndSeesTheWholeCrop) {
  torch::manual_seed(5);
  QNetwork dense(MakeNetworkShape("unet", NetworkHead::kDenseActionMap, 4, 1));
  QNetwork steering(MakeNetworkShape("unet", NetworkHead::kSteering, 6, 18));
  {
    torch::NoGradGuard no_grad;
    EXPECT_EQ(dense->forward(torch::zeros({2, 4, 96, 96})).sizes(), (std::vector<int64_t>{2, 1, 96, 96}));
    EXPECT_EQ(steering->forward(torch::zeros({1, 6, 96, 96})).sizes(), (std::vector<int64_t>{1, 18}));
  }
  // A change in one corner of the input reaches the Q value at the opposite corner: the receptive
  // field covers the crop, as the policy needs to see the receptacle from anywhere.
  const torch::Tensor input = torch::rand({1, 4, 96, 96}).requires_grad_(true);
  dense->forward(input).index({0, 0, 95, 95}).backward();
  EXPECT_GT(input.grad().index({0, torch::indexing::Slice(), 0, 0}).abs().sum().item<double>(), 0.0);
  const auto names = dense->named_parameters().keys();
  for (const char* name : {"encoder1.down.weight", "encoder4.block1.conv2.weight", "decoder1.bias", "output.weight"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
}

}  // namespace
}  // namespace sam::learner
