// The TorchScript export and the policy that reloads it.
#include "learner/q_networks/torchscript_policy.h"

#include <gtest/gtest.h>
#include <torch/script.h>
#include <torch/torch.h>

#include <algorithm>
#include <filesystem>

#include "learner/q_networks/networks.h"
#include "learner/q_networks/weight_health.h"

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

    // The loaded parameters are the network's, in its order, dots made underscores.
    const std::vector<NamedParameter> parameters = policy.Parameters();
    const auto originals = net->named_parameters();
    ASSERT_EQ(parameters.size(), originals.size());
    for (std::size_t t = 0; t < parameters.size(); ++t) {
      std::string expected_name = originals[t].key();
      std::replace(expected_name.begin(), expected_name.end(), '.', '_');
      EXPECT_EQ(parameters[t].name, expected_name);
      EXPECT_EQ(parameters[t].shape, originals[t].value().sizes().vec());
      const torch::Tensor flat_original = originals[t].value().detach().reshape({-1});
      ASSERT_EQ(parameters[t].values.size(), static_cast<std::size_t>(flat_original.numel()));
      EXPECT_EQ(parameters[t].values.back(), flat_original[flat_original.numel() - 1].item<float>());
    }
    std::filesystem::remove(path);
  }
}

INSTANTIATE_TEST_SUITE_P(ResNetAndUNet, TorchScriptExport, ::testing::Values("small", "unet"));

// What learner/pretrained/ ships loads as it is, beside the config it was trained with, answers a
// Q map, and has its convolutions whole (a policy trained into a pruned network would show here).
TEST(PretrainedPolicies, LoadBesideTheirConfigsWithWholeConvolutions) {
  const std::filesystem::path folder = std::filesystem::path(SAM_SOURCE_DIR) / "learner" / "pretrained";
  int policies = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".pt") continue;
    ++policies;
    SCOPED_TRACE(entry.path().string());
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(entry.path()).replace_extension(".yml")));
    EXPECT_LT(std::filesystem::file_size(entry.path()), 5u * 1024 * 1024);
    TorchScriptPolicy policy(entry.path().string(), 4, 96, 96, "cpu");
    EXPECT_EQ(policy.num_actions(), 96 * 96);
    EXPECT_LT(MeasureWeightHealth(policy.Parameters()).share_near_zero, 0.05);
  }
  EXPECT_GE(policies, 1);
}

}  // namespace
}  // namespace sam::learner
