// A camera's intrinsics and lens distortion, read from and written to the FileStorage YAML that
// OpenCV's calibration writes (camera_matrix, distortion_coefficients, image_width, image_height).
#pragma once

#include <opencv2/core.hpp>

#include <filesystem>
#include <optional>

namespace sam::bridge {

struct CameraIntrinsics {
  cv::Matx33d camera_matrix = cv::Matx33d::eye();                  // [fx 0 cx; 0 fy cy; 0 0 1], pixels
  cv::Mat distortion_coefficients = cv::Mat::zeros(1, 5, CV_64F);  // 1xN CV_64F, OpenCV's order (k1 k2 p1 p2 k3 ...)
  cv::Size image_size;

  static CameraIntrinsics Pinhole(double focal_px, cv::Size image_size);
};

// Throws ConfigError naming the file and the entry: unreadable file, missing entry, a matrix
// of the wrong shape, non-positive focal lengths, a coefficient count OpenCV does not use.
CameraIntrinsics LoadCameraIntrinsics(const std::filesystem::path& path);

// Writes atomically; `rms_reprojection_error_px` (when given) goes in as avg_reprojection_error.
void SaveCameraIntrinsics(const std::filesystem::path& path, const CameraIntrinsics& intrinsics,
                          std::optional<double> rms_reprojection_error_px = std::nullopt);

}  // namespace sam::bridge
