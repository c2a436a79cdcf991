#include "robot_bridge/vision/camera_config.h"

#include <cstdlib>

#include "robot_bridge/config/config_error.h"
#include "robot_bridge/config/yaml_fields.h"
#include "server/sim/text_values.h"

namespace sam::bridge {
namespace {

constexpr int kMaxImageSide_px = 16384;

std::filesystem::path ResolvePath(const std::string& text, const std::filesystem::path& base_dir) {
  if (text.rfind("~/", 0) == 0) {
    const char* home = std::getenv("HOME");
    if (home == nullptr) throw ConfigError("camera path '" + text + "' starts with '~/' but HOME is not set");
    return std::filesystem::path(home) / text.substr(2);
  }
  const std::filesystem::path path(text);
  return path.is_absolute() ? path : base_dir / path;
}

}  // namespace

CameraConfig ParseCameraConfig(const YAML::Node& camera, const std::filesystem::path& base_dir) {
  const YamlFields fields(camera, "camera");
  fields.RejectUnknownKeys({"source", "calibration", "frames_per_s", "width_px", "height_px"});
  CameraConfig config;
  const std::string source = fields.RequiredString("source");
  const bool all_digits = source.find_first_not_of("0123456789") == std::string::npos;
  if (all_digits) {
    const std::optional<int> index = sim::ParseIntegerText<int>(source);
    if (!index) fields.Fail("source", "device index '" + sim::ExcerptForMessage(source) + "' is too large");
    config.kind = CameraSourceKind::kDeviceIndex;
    config.device_index = *index;
  } else if (source.rfind("/dev/", 0) == 0) {
    config.kind = CameraSourceKind::kDevicePath;
    config.path = source;
  } else {
    config.path = ResolvePath(source, base_dir);
    const bool folder = source.back() == '/' || std::filesystem::is_directory(config.path);
    config.kind = folder ? CameraSourceKind::kImageFolder : CameraSourceKind::kVideoFile;
  }
  config.calibration_path = ResolvePath(fields.RequiredString("calibration"), base_dir);
  config.frames_per_s = fields.Has("frames_per_s") ? fields.RequiredDouble("frames_per_s", 0.0) : 30.0;
  config.width_px = fields.OptionalIntIn("width_px", 1, kMaxImageSide_px);
  config.height_px = fields.OptionalIntIn("height_px", 1, kMaxImageSide_px);
  if (config.width_px.has_value() != config.height_px.has_value()) {
    throw ConfigError(fields.where() + ": give both width_px and height_px, or neither");
  }
  return config;
}

std::string DescribeCameraSource(const CameraConfig& config) {
  switch (config.kind) {
    case CameraSourceKind::kDeviceIndex: return "camera device " + std::to_string(config.device_index);
    case CameraSourceKind::kDevicePath: return "camera device " + config.path.string();
    case CameraSourceKind::kVideoFile: return "video file " + config.path.string();
    case CameraSourceKind::kImageFolder: return "image folder " + config.path.string();
  }
  return "camera";
}

}  // namespace sam::bridge
