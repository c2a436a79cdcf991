#include "robot_bridge/vision/pose_filter.h"

#include <gtest/gtest.h>

#include "robot_bridge/config/config_error.h"

namespace sam::bridge {
namespace {

TEST(PoseFilterTest, HoldsInsideTheDeadbandAndSmoothsOutsideIt) {
  PoseFilter filter(PoseFilterOptions{.deadband_m = 0.002, .smoothing = 0.5});
  EXPECT_TRUE(filter.Update({0.1, 0.2, 0.0}, 0.0));
  EXPECT_TRUE(filter.Update({0.1015, 0.2, 0.005}, 0.033));
  EXPECT_EQ(filter.pose(), (sim::Pose2{0.1, 0.2, 0.0}));
  EXPECT_TRUE(filter.Update({0.11, 0.2, 0.1}, 0.066));
  EXPECT_NEAR(filter.pose().x_m, 0.105, 1e-12);
  EXPECT_NEAR(filter.pose().heading_rad, 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(filter.stamp_s(), 0.066);
}

TEST(PoseFilterTest, SmoothsHeadingsAcrossTheWrap) {
  PoseFilter filter(PoseFilterOptions{.smoothing = 0.5});
  filter.Update({0, 0, 3.1}, 0.0);
  filter.Update({0, 0, -3.1}, 0.1);
  EXPECT_NEAR(std::abs(filter.pose().heading_rad), 3.14159, 1e-3);
}

TEST(PoseFilterTest, AJumpTooFastForTheTimeIsRejectedUnlessItLasts) {
  PoseFilter filter(
      PoseFilterOptions{.smoothing = 1.0, .max_speed_m_per_s = 0.5, .jump_slack_m = 0.01, .confirm_jump_frames = 2});
  filter.Update({0, 0, 0}, 0.0);
  EXPECT_FALSE(filter.Update({0.2, 0, 0}, 0.1));  // 2 m/s
  EXPECT_TRUE(filter.Update({0.01, 0, 0}, 0.2));  // back where it could be
  EXPECT_TRUE(filter.Update({0.2, 0, 0}, 1.0));   // slow enough after a second
  EXPECT_FALSE(filter.Update({0.5, 0, 0}, 1.1));
  EXPECT_FALSE(filter.Update({0.8, 0.3, 0}, 1.2));  // a different jump: not the same move
  EXPECT_TRUE(filter.Update({0.8, 0.3, 0}, 1.3));   // the same jump again: taken
  EXPECT_EQ(filter.pose(), (sim::Pose2{0.8, 0.3, 0}));
  EXPECT_FALSE(filter.Update({0.8, 0.3, 2.5}, 1.35));  // half a turn in 50 ms
}

TEST(PoseFilterTest, ImpossibleOptionsAreNamed) {
  try {
    CheckPoseFilterOptions(PoseFilterOptions{.max_speed_m_per_s = 0}, "robot_filter");
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_STREQ(error.what(), "robot_filter.max_speed_m_per_s must be > 0, got 0");
  }
  EXPECT_THROW(CheckPoseFilterOptions(PoseFilterOptions{.confirm_jump_frames = 0}, "f"), ConfigError);
}

}  // namespace
}  // namespace sam::bridge
