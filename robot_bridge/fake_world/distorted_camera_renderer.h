// Draws planar pieces of a 3-D scene as a real camera with lens distortion would see them: flat
// polygons and textures are drawn perspective-correct into a supersampled pinhole canvas (painter's
// order: the caller draws far things first), which is then averaged down, distorted through a
// remap table computed once, blurred and given sensor noise.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

#include "robot_bridge/vision/camera_intrinsics.h"
#include "robot_bridge/vision/camera_pose.h"

namespace sam::bridge {

class DistortedCameraRenderer {
 public:
  // `supersample` canvas pixels per image pixel along each axis (1..4).
  DistortedCameraRenderer(const CameraIntrinsics& intrinsics, int supersample = 2);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

  // Starts a picture seen from `pose`, the canvas filled with `background_bgr`.
  void Begin(const CameraPose& pose, const cv::Scalar& background_bgr);
  // A convex planar polygon (room metres) in one colour; skipped when any corner is behind the camera.
  void FillConvexPolygon(const std::vector<cv::Point3d>& corners_m, const cv::Scalar& bgr);
  // A texture (CV_8UC3, or CV_8UC1 drawn grey) on a plane: texel (column a, row b) covers the
  // parallelogram origin_m + [a, a+1] * column_step_m + [b, b+1] * row_step_m. Sharp texels are
  // kept sharp: the texture is enlarged by whole texels to about the canvas's resolution first.
  void DrawTexture(const cv::Mat& texture, const cv::Point3d& origin_m, const cv::Vec3d& column_step_m,
                   const cv::Vec3d& row_step_m);
  // The finished camera image (CV_8UC3, the calibrated size); `noise_std` in grey levels. The noise
  // is a window, at an offset drawn from `rng`, of a noise field drawn once per standard deviation
  // (drawing millions of normal samples per frame would cost more than the rest of the picture).
  cv::Mat Finish(double blur_sigma_px, double noise_std, cv::RNG& rng);

  // Where a room point appears in the (distorted) camera image, for the pose of the last Begin.
  cv::Point2d ProjectToImage(const cv::Point3d& room_m) const;

 private:
  cv::Point2d ProjectToCanvas(const cv::Vec3d& camera_point) const;

  CameraIntrinsics intrinsics_;
  int supersample_;
  cv::Point2d canvas_origin_px_;  // the undistorted pixel of the 1x canvas's pixel (0, 0)
  cv::Size canvas_size_;          // supersampled
  cv::Matx33d canvas_matrix_;     // camera coordinates -> supersampled canvas pixels
  cv::Mat distort_map1_, distort_map2_;
  CameraPose pose_;
  cv::Mat canvas_;
  double noise_field_std_ = 0.0;
  cv::Mat noise_field_;  // CV_16SC3, larger than the image by kNoiseSlack_px each way
};

}  // namespace sam::bridge
