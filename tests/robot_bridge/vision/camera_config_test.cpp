#include "robot_bridge/vision/camera_config.h"

#include <gtest/gtest.h>

#include "robot_bridge/config/config_error.h"

namespace sam::bridge {
namespace {

CameraConfig Parse(const std::string& text, const std::filesystem::path& base = "/stations") {
  return ParseCameraConfig(YAML::Load(text), base);
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(CameraConfigTest, TellsTheKindOfSourceAndResolvesPaths) {
  CameraConfig index = Parse("{source: '0', calibration: camera.yaml}");
  EXPECT_EQ(index.kind, CameraSourceKind::kDeviceIndex);
  EXPECT_EQ(index.device_index, 0);
  EXPECT_EQ(index.calibration_path, "/stations/camera.yaml");
  EXPECT_DOUBLE_EQ(index.frames_per_s, 30.0);
  EXPECT_FALSE(index.width_px.has_value());

  CameraConfig device = Parse("{source: /dev/video2, calibration: /etc/cam.yaml, width_px: 1280, height_px: 720}");
  EXPECT_EQ(device.kind, CameraSourceKind::kDevicePath);
  EXPECT_EQ(device.path, "/dev/video2");
  EXPECT_EQ(device.calibration_path, "/etc/cam.yaml");
  EXPECT_EQ(*device.width_px, 1280);

  CameraConfig video = Parse("{source: clips/run.mp4, calibration: c.yaml, frames_per_s: 15}");
  EXPECT_EQ(video.kind, CameraSourceKind::kVideoFile);
  EXPECT_EQ(video.path, "/stations/clips/run.mp4");
  EXPECT_DOUBLE_EQ(video.frames_per_s, 15.0);

  EXPECT_EQ(Parse("{source: frames/, calibration: c.yaml}").kind, CameraSourceKind::kImageFolder);
  const std::filesystem::path temp = testing::TempDir();
  EXPECT_EQ(Parse("{source: " + temp.string() + ", calibration: c.yaml}").kind, CameraSourceKind::kImageFolder);
}

TEST(CameraConfigTest, ErrorsNameTheKeyAndWhatIsAllowed) {
  EXPECT_EQ(ErrorOf("{source: '0'}"), "camera: missing required key 'calibration'");
  EXPECT_EQ(ErrorOf("{source: '0', calibration: c.yaml, fps: 3}"),
            "camera: unknown key 'fps'; allowed keys: source, calibration, frames_per_s, width_px, height_px");
  EXPECT_EQ(ErrorOf("{source: '0', calibration: c.yaml, frames_per_s: 0}"),
            "camera.frames_per_s must be greater than 0, got 0");
  EXPECT_EQ(ErrorOf("{source: '0', calibration: c.yaml, width_px: 640}"),
            "camera: give both width_px and height_px, or neither");
  EXPECT_EQ(ErrorOf("{source: '0', calibration: c.yaml, width_px: 0, height_px: 4}"),
            "camera.width_px must be an integer in [1, 16384], got '0'");
  EXPECT_EQ(ErrorOf("[1, 2]"), "camera must be a mapping of keys to values, got a list");
}

}  // namespace
}  // namespace sam::bridge
