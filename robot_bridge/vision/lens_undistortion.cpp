#include "robot_bridge/vision/lens_undistortion.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cassert>

namespace sam::bridge {

LensUndistortion::LensUndistortion(const CameraIntrinsics& intrinsics) : intrinsics_(intrinsics) {
  const cv::Mat matrix(intrinsics_.camera_matrix);
  cv::initUndistortRectifyMap(matrix, intrinsics_.distortion_coefficients, cv::noArray(), matrix,
                              intrinsics_.image_size, CV_16SC2, map_x_, map_y_);
}

cv::Mat LensUndistortion::UndistortImage(const cv::Mat& image) const {
  assert(image.size() == intrinsics_.image_size);
  cv::Mat undistorted;
  cv::remap(image, undistorted, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return undistorted;
}

std::vector<cv::Point2d> LensUndistortion::UndistortPoints(const std::vector<cv::Point2d>& distorted_px) const {
  if (distorted_px.empty()) return {};
  std::vector<cv::Point2d> undistorted;
  const cv::Mat matrix(intrinsics_.camera_matrix);
  // More iterations than the default five: wide lenses need them near the image corners.
  cv::undistortPoints(distorted_px, undistorted, matrix, intrinsics_.distortion_coefficients, cv::noArray(), matrix,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-10));
  return undistorted;
}

std::vector<cv::Point2d> LensUndistortion::DistortPoints(const std::vector<cv::Point2d>& undistorted_px) const {
  if (undistorted_px.empty()) return {};
  const cv::Matx33d& k = intrinsics_.camera_matrix;
  std::vector<cv::Point3d> rays;
  rays.reserve(undistorted_px.size());
  for (const cv::Point2d& p : undistorted_px) {
    const double y = (p.y - k(1, 2)) / k(1, 1);
    rays.emplace_back((p.x - k(0, 2) - k(0, 1) * y) / k(0, 0), y, 1.0);
  }
  std::vector<cv::Point2d> distorted;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(k), intrinsics_.distortion_coefficients,
                    distorted);
  return distorted;
}

}  // namespace sam::bridge
