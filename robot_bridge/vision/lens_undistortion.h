// Removing lens distortion: whole images through remap tables computed once, and single points.
// Undistorted pixels are those of an ideal pinhole camera with the same camera matrix.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

#include "robot_bridge/vision/camera_intrinsics.h"

namespace sam::bridge {

class LensUndistortion {
 public:
  explicit LensUndistortion(const CameraIntrinsics& intrinsics);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

  // Asserts the image has the calibrated size.
  cv::Mat UndistortImage(const cv::Mat& image) const;

  std::vector<cv::Point2d> UndistortPoints(const std::vector<cv::Point2d>& distorted_px) const;
  // Where an ideal pinhole pixel appears in the real (distorted) image: for drawing on camera images.
  std::vector<cv::Point2d> DistortPoints(const std::vector<cv::Point2d>& undistorted_px) const;

 private:
  CameraIntrinsics intrinsics_;
  cv::Mat map_x_, map_y_;  // fixed-point remap tables
};

}  // namespace sam::bridge
