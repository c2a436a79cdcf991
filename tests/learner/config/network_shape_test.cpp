// The layer widths of the two network sizes, and an unknown size named with the allowed ones.
#include "learner/config/network_shape.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace sam::learner {
namespace {

TEST(NetworkShape, ThePaperSizeIsResNet18Widths) {
  const NetworkShape shape = MakeNetworkShape("paper", NetworkHead::kDenseActionMap, 4, 1);
  EXPECT_EQ(shape.head, NetworkHead::kDenseActionMap);
  EXPECT_EQ(shape.input_channels, 4);
  EXPECT_EQ(shape.num_outputs, 1);
  EXPECT_EQ(shape.stem_channels, 64);
  EXPECT_EQ(shape.stage_channels, (std::array<int, 4>{64, 128, 256, 512}));
  EXPECT_EQ(shape.head_channels, (std::array<int, 2>{128, 32}));
}

TEST(NetworkShape, TheSmallSizeKeepsTheHeadInputsAndOutputs) {
  const NetworkShape shape = MakeNetworkShape("small", NetworkHead::kSteering, 6, 18);
  EXPECT_EQ(shape.head, NetworkHead::kSteering);
  EXPECT_EQ(shape.input_channels, 6);
  EXPECT_EQ(shape.num_outputs, 18);
  EXPECT_EQ(shape.stem_channels, 16);
  EXPECT_EQ(shape.stage_channels, (std::array<int, 4>{16, 16, 32, 32}));
  EXPECT_EQ(shape.head_channels, (std::array<int, 2>{16, 8}));
}

TEST(NetworkShape, TheUNetIsItsOwnTopologyWithTheHeadInputsAndOutputs) {
  const NetworkShape shape = MakeNetworkShape("unet", NetworkHead::kDenseActionMap, 4, 1);
  EXPECT_EQ(shape.topology, NetworkTopology::kUNet);
  EXPECT_EQ(shape.input_channels, 4);
  EXPECT_EQ(shape.num_outputs, 1);
  EXPECT_EQ(shape.unet_channels, (std::array<int, 4>{16, 32, 48, 64}));
  EXPECT_EQ(MakeNetworkShape("small", NetworkHead::kDenseActionMap, 4, 1).topology, NetworkTopology::kResNet);
}

TEST(NetworkShape, AnUnknownSizeIsNamedWithTheAllowedOnes) {
  try {
    MakeNetworkShape("huge", NetworkHead::kDenseActionMap, 4, 1);
    FAIL() << "size 'huge' was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "unknown network size 'huge' (allowed: paper, small, unet)");
  }
  EXPECT_THROW(MakeNetworkShape("Paper", NetworkHead::kDenseActionMap, 4, 1), std::invalid_argument);
}

}  // namespace
}  // namespace sam::learner
