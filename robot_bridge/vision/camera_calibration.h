// Calibrating a camera from photographs of a chessboard or a ChArUco board (OpenCV's calib3d and
// the aruco module of opencv_contrib, packaged in Debian as libopencv-contrib-dev).
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "robot_bridge/vision/camera_intrinsics.h"

namespace sam::bridge {

enum class CalibrationBoardKind { kChessboard, kCharuco };

struct CalibrationBoard {
  CalibrationBoardKind kind = CalibrationBoardKind::kChessboard;
  int squares_x = 10;  // squares along the board's width (a chessboard has one inner corner fewer)
  int squares_y = 7;
  double square_m = 0.025;
  double marker_m = 0.018;                  // ChArUco only: the markers inside the white squares
  std::string dictionary = "DICT_5X5_100";  // ChArUco only

  // An image of the board, `pixels_per_square` per square, with a white margin of one square.
  cv::Mat Draw(int pixels_per_square) const;
};

// The ArUco dictionary names the ChArUco board may use.
const std::vector<std::string>& CharucoDictionaryNames();

struct CalibrationImage {
  std::string name;  // for messages
  cv::Mat image;
};

struct CalibrationResult {
  CameraIntrinsics intrinsics;
  double rms_reprojection_error_px = 0.0;
  std::vector<std::string> used;
  std::vector<std::string> rejected;  // the board was not found (enough) in these
};

// Throws ConfigError for an impossible board, images of different sizes, or fewer than
// `min_views` images in which the board was found (naming the rejected ones).
CalibrationResult CalibrateCamera(const std::vector<CalibrationImage>& images, const CalibrationBoard& board,
                                  int min_views = 4);

}  // namespace sam::bridge
