// The share of near-zero convolution weights: what it counts, and what a fresh network has.
#include "learner/q_networks/weight_health.h"

#include <gtest/gtest.h>

#include "learner/q_networks/dqn_agent.h"

namespace sam::learner {
namespace {

TEST(WeightHealth, CountsConvolutionWeightsBelowTheThresholdOnly) {
  const std::vector<NamedParameter> parameters = {
      {"conv_weight", {2, 1, 1, 2}, {0.0f, 5e-4f, -2e-3f, 0.5f}},   // two of four below 1e-3
      {"conv_bias", {2}, {0.0f, 0.0f}},                             // not a convolution's weights
      {"fc_weight", {3, 2}, {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f}},  // nor this
      {"other_weight", {1, 1, 2, 2}, {-9e-4f, 1.0f, -1.0f, 1.0f}},  // one of four
  };
  const WeightHealth health = MeasureWeightHealth(parameters);
  EXPECT_EQ(health.threshold, kNearZeroWeight);
  EXPECT_EQ(health.convolution_weights, 8);
  EXPECT_DOUBLE_EQ(health.share_near_zero, 3.0 / 8.0);
  ASSERT_EQ(health.tensors.size(), 2u);
  EXPECT_EQ(health.tensors[0].name, "conv_weight");
  EXPECT_DOUBLE_EQ(health.tensors[0].share_near_zero, 0.5);
  EXPECT_EQ(health.tensors[1].weights, 4);
  EXPECT_DOUBLE_EQ(health.tensors[1].share_near_zero, 0.25);
  EXPECT_DOUBLE_EQ(MeasureWeightHealth(parameters, 0.6).share_near_zero, 5.0 / 8.0);
  EXPECT_EQ(MeasureWeightHealth({}).convolution_weights, 0);
  EXPECT_EQ(MeasureWeightHealth({}).share_near_zero, 0.0);
}

TEST(WeightHealth, AFreshNetworkHasFewNearZeroWeights) {
  for (const char* size : {"small", "unet"}) {
    DqnSettings settings;
    settings.network = MakeNetworkShape(size, NetworkHead::kDenseActionMap, 4, 1);
    settings.device = "cpu";
    const WeightHealth health = MeasureWeightHealth(DqnAgent(settings).OnlineParameters());
    EXPECT_GT(health.convolution_weights, 10000) << size;
    EXPECT_LT(health.share_near_zero, 0.05) << size;
  }
}

}  // namespace
}  // namespace sam::learner
