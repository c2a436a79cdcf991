#include "robot_bridge/vision/camera_intrinsics.h"

#include <cmath>

#include "robot_bridge/config/config_error.h"
#include "server/files/atomic_file.h"

namespace sam::bridge {
namespace {

bool IsDistortionCount(int count) { return count == 4 || count == 5 || count == 8 || count == 12 || count == 14; }

}  // namespace

CameraIntrinsics CameraIntrinsics::Pinhole(double focal_px, cv::Size image_size) {
  CameraIntrinsics intrinsics;
  intrinsics.camera_matrix = {focal_px, 0, (image_size.width - 1) / 2.0, 0, focal_px, (image_size.height - 1) / 2.0, 0,
                              0,        1};
  intrinsics.image_size = image_size;
  return intrinsics;
}

CameraIntrinsics LoadCameraIntrinsics(const std::filesystem::path& path) {
  const std::string name = path.string();
  cv::FileStorage storage;
  try {
    if (!storage.open(name, cv::FileStorage::READ)) {
      throw ConfigError("cannot read camera calibration file '" + name + "'");
    }
  } catch (const cv::Exception& error) {
    throw ConfigError("camera calibration file '" + name + "' is not OpenCV FileStorage: " + error.msg);
  }
  auto require = [&](const char* key) {
    cv::FileNode node = storage[key];
    if (node.empty()) {
      throw ConfigError(name + ": missing '" + key +
                        "' (an OpenCV calibration file has camera_matrix, distortion_coefficients, "
                        "image_width and image_height)");
    }
    return node;
  };
  CameraIntrinsics intrinsics;
  cv::Mat matrix, distortion;
  int width = 0, height = 0;
  try {
    require("camera_matrix") >> matrix;
    require("distortion_coefficients") >> distortion;
    require("image_width") >> width;
    require("image_height") >> height;
  } catch (const cv::Exception& error) {
    throw ConfigError(name + ": unreadable entry: " + error.msg);
  }
  if (matrix.rows != 3 || matrix.cols != 3) {
    throw ConfigError(name + ": camera_matrix must be 3x3, got " + std::to_string(matrix.rows) + "x" +
                      std::to_string(matrix.cols));
  }
  matrix.convertTo(matrix, CV_64F);
  intrinsics.camera_matrix = cv::Matx33d(matrix);
  const double fx = intrinsics.camera_matrix(0, 0), fy = intrinsics.camera_matrix(1, 1);
  if (!(fx > 0) || !(fy > 0) || !std::isfinite(fx) || !std::isfinite(fy)) {
    throw ConfigError(name + ": camera_matrix focal lengths must be positive, got fx " + std::to_string(fx) + ", fy " +
                      std::to_string(fy));
  }
  const int count = static_cast<int>(distortion.total());
  if (!IsDistortionCount(count) || (distortion.rows != 1 && distortion.cols != 1)) {
    throw ConfigError(name + ": distortion_coefficients must be a vector of 4, 5, 8, 12 or 14 values, got " +
                      std::to_string(distortion.rows) + "x" + std::to_string(distortion.cols));
  }
  distortion.reshape(1, 1).convertTo(intrinsics.distortion_coefficients, CV_64F);
  if (width <= 0 || height <= 0) {
    throw ConfigError(name + ": image_width and image_height must be positive, got " + std::to_string(width) + " x " +
                      std::to_string(height));
  }
  intrinsics.image_size = {width, height};
  return intrinsics;
}

void SaveCameraIntrinsics(const std::filesystem::path& path, const CameraIntrinsics& intrinsics,
                          std::optional<double> rms_reprojection_error_px) {
  cv::FileStorage storage(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  storage << "image_width" << intrinsics.image_size.width;
  storage << "image_height" << intrinsics.image_size.height;
  storage << "camera_matrix" << cv::Mat(intrinsics.camera_matrix);
  storage << "distortion_coefficients" << intrinsics.distortion_coefficients;
  if (rms_reprojection_error_px) storage << "avg_reprojection_error" << *rms_reprojection_error_px;
  files::WriteFileAtomically(path, storage.releaseAndGetString());
}

}  // namespace sam::bridge
