// Where frames come from: a live camera (OpenCV VideoCapture by index or device path), a video
// file, or a folder of images read in sorted file-name order, all behind one interface.
#pragma once

#include <opencv2/core.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "robot_bridge/vision/camera_config.h"

namespace sam::bridge {

struct CameraFrame {
  cv::Mat bgr;  // CV_8UC3
  double stamp_s = 0.0;
};

class CameraSource {
 public:
  virtual ~CameraSource() = default;
  // The next frame; nullopt at the end of a file or folder. Throws CameraError when a live camera
  // stops delivering or an image cannot be decoded.
  virtual std::optional<CameraFrame> Read() = 0;
  virtual std::string Describe() const = 0;
};

// Live frames are stamped with `now_s()`; frames of a file or folder with index / frames_per_s.
// Throws CameraError naming the source when it cannot be opened (or a folder holds no images).
std::unique_ptr<CameraSource> OpenCameraSource(const CameraConfig& config, std::function<double()> now_s);

}  // namespace sam::bridge
