// The camera section of a station in the bridge config:
//
//   camera: {source: "0" | /dev/video0 | clip.mp4 | frames/, calibration: camera.yaml,
//            frames_per_s: 30, width_px: 1280, height_px: 720}
//
// `source` is a capture device index (digits), a device path (/dev/...), a video file, or a folder
// of images (an existing folder or a path ending in '/'), read in sorted order. `calibration` is
// the OpenCV FileStorage YAML of the camera's intrinsics. `frames_per_s` stamps frames of files and
// folders (live frames are stamped by the clock). `width_px`/`height_px` ask a live camera for a size.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <optional>
#include <string>

namespace sam::bridge {

enum class CameraSourceKind { kDeviceIndex, kDevicePath, kVideoFile, kImageFolder };

struct CameraConfig {
  CameraSourceKind kind = CameraSourceKind::kDeviceIndex;
  int device_index = 0;
  std::filesystem::path path;  // device, video file or folder, resolved against the config's folder
  std::filesystem::path calibration_path;
  double frames_per_s = 30.0;
  std::optional<int> width_px;
  std::optional<int> height_px;
};

// Relative paths resolve against `base_dir` (the config file's folder); '~/' against $HOME.
// Throws ConfigError naming the key, the value and what is allowed.
CameraConfig ParseCameraConfig(const YAML::Node& camera, const std::filesystem::path& base_dir);

std::string DescribeCameraSource(const CameraConfig& config);

}  // namespace sam::bridge
