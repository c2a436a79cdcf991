// Synthetic photographs of a calibration board, seen by a known distorted camera from several
// places: what a person waving a printed board in front of the camera would take.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "robot_bridge/fake_world/distorted_camera_renderer.h"
#include "robot_bridge/vision/camera_calibration.h"

namespace sam::bridge::testing_scene {

inline CameraIntrinsics CalibrationCamera() {
  CameraIntrinsics intrinsics = CameraIntrinsics::Pinhole(600.0, {640, 480});
  intrinsics.camera_matrix(0, 2) = 322.0;
  intrinsics.camera_matrix(1, 2) = 236.0;
  intrinsics.distortion_coefficients = (cv::Mat_<double>(1, 5) << -0.25, 0.08, 0.0, 0.0, 0.0);
  return intrinsics;
}

inline std::vector<CalibrationImage> CalibrationViews(const CalibrationBoard& board, const CameraIntrinsics& intrinsics,
                                                      int views = 12) {
  const int pixels_per_square = board.kind == CalibrationBoardKind::kCharuco ? 48 : 1;
  const cv::Mat texture = board.Draw(pixels_per_square);
  const double texel_m = board.square_m / pixels_per_square;
  // Printed side up, its top row towards +y (seen from above, not mirrored).
  const cv::Point3d origin(-board.square_m, (board.squares_y + 1) * board.square_m, 0);
  const cv::Point3d centre(board.squares_x * board.square_m / 2, board.squares_y * board.square_m / 2, 0);
  DistortedCameraRenderer renderer(intrinsics, 2);
  cv::RNG rng(5);
  std::vector<CalibrationImage> images;
  for (int view = 0; view < views; ++view) {
    const double angle = 2 * 3.14159265358979 * view / views;
    const double reach = 0.06 + 0.05 * (view % 3);
    const cv::Point3d eye =
        centre + cv::Point3d(reach * std::cos(angle), reach * std::sin(angle), 0.45 + 0.04 * (view % 4));
    // Aimed off the board's centre so that it reaches into the image's corners in some views.
    const cv::Point3d target = centre + cv::Point3d(0.08 * std::cos(3 * angle), 0.06 * std::sin(2 * angle), 0);
    renderer.Begin(LookAt(eye, target, {std::sin(0.4 * view), std::cos(0.4 * view), 0}), cv::Scalar(90, 95, 100));
    renderer.DrawTexture(texture, origin, {texel_m, 0, 0}, {0, -texel_m, 0});
    images.push_back({"view" + std::to_string(view), renderer.Finish(0.6, 2.0, rng)});
  }
  return images;
}

}  // namespace sam::bridge::testing_scene
