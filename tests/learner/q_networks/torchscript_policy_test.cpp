// The TorchScript export and the policy that reloads it.
#include "learner/q_networks/torchscript_policy.h"

#include <gtest/gtest.h>
#include <torch/script.h>
#include <torch/torch.h>

#include <filesystem>

#include "learner/q_networks/networks.h"

namespace sam::learner {
namespace {

class TorchScriptExport : public ::testing::TestWithParam<const char*> {};

TEST_P(TorchScriptExport, ReloadsAndGivesTheSameQMap) {
  for (NetworkHead head : {NetworkHead::kDenseActionMap, NetworkHead::kSteering}) {
    torch::manual_seed(7);
    const int channels = head == NetworkHead::kSteering ? 6 : 4;
    QNetwork net(MakeNetworkShape(GetParam(), head, channels, head == NetworkHead::kSteering ? 18 : 1));
    const auto path = (std::filesystem::temp_directory_path() / (std::string("sam_policy_test_") + GetParam() + "_" +
                                                                 std::to_string(static_cast<int>(head)) + ".pt"))
                          .string();
    ExportTorchScript(net, path);
    auto loaded = torch::jit::load(path);
    torch::NoGradGuard no_grad;
    const auto input = torch::rand({3, channels, 96, 96});
    const auto expected = net->forward(input);
    const auto actual = loaded.forward({input}).toTensor();
    ASSERT_EQ(actual.sizes(), expected.sizes());
    EXPECT_TRUE(torch::allclose(actual, expected, 1e-5, 1e-6));
    EXPECT_EQ(loaded.attr("num_input_channels").toInt(), channels);

    TorchScriptPolicy policy(path, channels, 96, 96, "cpu");
    EXPECT_EQ(policy.num_actions(), head == NetworkHead::kSteering ? 18 : 96 * 96);
    const auto contiguous = input.contiguous();
    const auto q = policy.QValues(contiguous.data_ptr<float>(), 3);
    const auto flat = expected.reshape({-1});
    ASSERT_EQ(q.size(), static_cast<size_t>(flat.numel()));
    for (int i = 0; i < flat.numel(); i += 97) EXPECT_NEAR(q[i], flat[i].item<float>(), 1e-5);
    std::filesystem::remove(path);
  }
}

INSTANTIATE_TEST_SUITE_P(ResNetAndUNet, TorchScriptExport, ::testing::Values("small", "unet"));

}  // namespace
}  // namespace sam::learner
