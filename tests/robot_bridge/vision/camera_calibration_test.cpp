#include "robot_bridge/vision/camera_calibration.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "robot_bridge/config/config_error.h"
#include "tests/robot_bridge/vision/calibration_views.h"

namespace sam::bridge {
namespace {

void ExpectNearTruth(const CalibrationResult& result, const CameraIntrinsics& truth) {
  const cv::Matx33d& k = result.intrinsics.camera_matrix;
  EXPECT_NEAR(k(0, 0), truth.camera_matrix(0, 0), 6.0);  // 1 %
  EXPECT_NEAR(k(1, 1), truth.camera_matrix(1, 1), 6.0);
  EXPECT_NEAR(k(0, 2), truth.camera_matrix(0, 2), 4.0);
  EXPECT_NEAR(k(1, 2), truth.camera_matrix(1, 2), 4.0);
  EXPECT_NEAR(result.intrinsics.distortion_coefficients.at<double>(0, 0),
              truth.distortion_coefficients.at<double>(0, 0), 0.03);
  EXPECT_LT(result.rms_reprojection_error_px, 0.5);
  EXPECT_EQ(result.intrinsics.image_size, truth.image_size);
  // What matters downstream: points undistort to where the true camera would put them.
  std::vector<cv::Point2d> edge = {{110, 90}, {530, 90}, {320, 400}, {520, 380}};  // where the views put board corners
  std::vector<cv::Point2d> by_truth, by_result;
  cv::undistortPoints(edge, by_truth, cv::Mat(truth.camera_matrix), truth.distortion_coefficients, cv::noArray(),
                      cv::Mat(truth.camera_matrix));
  cv::undistortPoints(edge, by_result, cv::Mat(k), result.intrinsics.distortion_coefficients, cv::noArray(),
                      cv::Mat(truth.camera_matrix));
  for (std::size_t i = 0; i < edge.size(); ++i) EXPECT_LT(cv::norm(by_truth[i] - by_result[i]), 2.0) << edge[i];
}

TEST(CameraCalibrationTest, RecoversTheCameraFromChessboardViews) {
  const CameraIntrinsics truth = testing_scene::CalibrationCamera();
  CalibrationBoard board;
  std::vector<CalibrationImage> images = testing_scene::CalibrationViews(board, truth);
  images.push_back({"blank", cv::Mat(truth.image_size, CV_8UC3, cv::Scalar(128, 128, 128))});
  const CalibrationResult result = CalibrateCamera(images, board);
  EXPECT_EQ(result.used.size(), 12u);
  EXPECT_EQ(result.rejected, std::vector<std::string>{"blank"});
  ExpectNearTruth(result, truth);
}

TEST(CameraCalibrationTest, RecoversTheCameraFromCharucoViews) {
  const CameraIntrinsics truth = testing_scene::CalibrationCamera();
  CalibrationBoard board;
  board.kind = CalibrationBoardKind::kCharuco;
  const CalibrationResult result = CalibrateCamera(testing_scene::CalibrationViews(board, truth), board);
  EXPECT_GE(result.used.size(), 10u);
  ExpectNearTruth(result, truth);
}

TEST(CameraCalibrationTest, TooFewViewsOrABadBoardAreRefusedNamingThem) {
  const CameraIntrinsics truth = testing_scene::CalibrationCamera();
  CalibrationBoard board;
  std::vector<CalibrationImage> images = testing_scene::CalibrationViews(board, truth, 3);
  images.push_back({"blank", cv::Mat(truth.image_size, CV_8UC3, cv::Scalar(128, 128, 128))});
  try {
    CalibrateCamera(images, board);
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_STREQ(error.what(), "calibration found the board in 3 of 4 images, at least 4 needed; not found in: blank");
  }
  images.push_back({"small", cv::Mat(100, 100, CV_8UC3, cv::Scalar(0))});
  EXPECT_THROW(CalibrateCamera(images, board), ConfigError);
  board.kind = CalibrationBoardKind::kCharuco;
  board.dictionary = "DICT_5X5_10";
  try {
    CalibrateCamera(images, board);
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("unknown ArUco dictionary 'DICT_5X5_10' (did you mean"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace sam::bridge
