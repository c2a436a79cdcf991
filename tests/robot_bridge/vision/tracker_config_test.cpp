#include "robot_bridge/vision/tracker_config.h"

#include <gtest/gtest.h>

#include "robot_bridge/config/config_error.h"

namespace sam::bridge {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseTrackerOptions(YAML::Load(text));
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(TrackerConfigTest, DefaultsWithoutASectionAndEveryKeyRead) {
  const TrackerOptions defaults = ParseTrackerOptions(YAML::Node());
  EXPECT_DOUBLE_EQ(defaults.detector.decimate, 2.0);
  EXPECT_EQ(defaults.cube_missing_frames, 5);

  const TrackerOptions options = ParseTrackerOptions(YAML::Load(
      "{decimate: 1.5, blur_sigma_px: 0.8, threads: 2, min_decision_margin: 40, max_hamming: 0, min_corner_tags: 4,"
      " cube_missing_frames: 8, receptacle_frames: 3, deadband_m: 0.002, deadband_deg: 1.0, smoothing: 0.8,"
      " max_robot_speed_m_per_s: 0.3, max_cube_speed_m_per_s: 0.6, confirm_jump_frames: 4}"));
  EXPECT_DOUBLE_EQ(options.detector.decimate, 1.5);
  EXPECT_DOUBLE_EQ(options.detector.blur_sigma_px, 0.8);
  EXPECT_EQ(options.detector.threads, 2);
  EXPECT_DOUBLE_EQ(options.min_decision_margin, 40);
  EXPECT_EQ(options.max_hamming, 0);
  EXPECT_EQ(options.room_frame.min_corner_tags, 4);
  EXPECT_EQ(options.cube_missing_frames, 8);
  EXPECT_EQ(options.receptacle_frames, 3);
  EXPECT_DOUBLE_EQ(options.cube_filter.deadband_m, 0.002);
  EXPECT_NEAR(options.robot_filter.deadband_rad, 0.0174533, 1e-6);
  EXPECT_DOUBLE_EQ(options.robot_filter.smoothing, 0.8);
  EXPECT_DOUBLE_EQ(options.robot_filter.max_speed_m_per_s, 0.3);
  EXPECT_DOUBLE_EQ(options.cube_filter.max_speed_m_per_s, 0.6);
  EXPECT_EQ(options.cube_filter.confirm_jump_frames, 4);
}

TEST(TrackerConfigTest, ErrorsNameTheKeyAndWhatIsAllowed) {
  EXPECT_EQ(ErrorOf("{decimat: 2}").substr(0, 52), "tracking: unknown key 'decimat' (did you mean 'decim");
  EXPECT_EQ(ErrorOf("{decimate: 0.5}"), "detector decimate must be a number >= 1, got 0.5");
  EXPECT_EQ(ErrorOf("{smoothing: 2}"), "tracking.smoothing must be in (0, 1], got 2");
  EXPECT_EQ(ErrorOf("{max_hamming: 5}"), "tracking.max_hamming must be an integer in [0, 3], got '5'");
  EXPECT_EQ(ErrorOf("{threads: many}"), "tracking.threads must be an integer, got 'many'");
}

}  // namespace
}  // namespace sam::bridge
