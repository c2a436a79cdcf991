#include "robot_bridge/vision/camera_intrinsics.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "robot_bridge/config/config_error.h"
#include "robot_bridge/vision/lens_undistortion.h"
#include "tests/robot_bridge/vision/synthetic_scene.h"

namespace sam::bridge {
namespace {

std::filesystem::path TempFile(const std::string& name) { return std::filesystem::path(testing::TempDir()) / name; }

std::string LoadError(const std::string& text) {
  const auto path = TempFile("intrinsics_error.yaml");
  std::ofstream(path) << text;
  try {
    LoadCameraIntrinsics(path);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(CameraIntrinsicsTest, ASavedFileReadsBackTheSame) {
  const CameraIntrinsics original = testing_scene::Intrinsics();
  const auto path = TempFile("intrinsics_round_trip.yaml");
  SaveCameraIntrinsics(path, original, 0.31);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  const CameraIntrinsics loaded = LoadCameraIntrinsics(path);
  EXPECT_EQ(loaded.image_size, original.image_size);
  for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(loaded.camera_matrix.val[i], original.camera_matrix.val[i]);
  ASSERT_EQ(loaded.distortion_coefficients.total(), 5u);
  EXPECT_EQ(cv::norm(loaded.distortion_coefficients, original.distortion_coefficients, cv::NORM_INF), 0.0);
  cv::FileStorage storage(path.string(), cv::FileStorage::READ);
  EXPECT_DOUBLE_EQ(static_cast<double>(storage["avg_reprojection_error"]), 0.31);
}

// The layout OpenCV's own calibration sample writes: opencv-matrix nodes and a column vector.
TEST(CameraIntrinsicsTest, ReadsTheFileOpenCvCalibrationWrites) {
  const auto path = TempFile("intrinsics_opencv.yml");
  std::ofstream(path) << R"(%YAML:1.0
---
calibration_time: "Mon 14 Dec 2026"
nr_of_frames: 20
image_width: 640
image_height: 480
board_width: 9
board_height: 6
square_size: 2.5e-02
flags: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 6.1e+02, 0., 3.2e+02, 0., 6.2e+02, 2.4e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -0.2, 0.05, 0., 0., 0. ]
avg_reprojection_error: 0.21
)";
  const CameraIntrinsics loaded = LoadCameraIntrinsics(path);
  EXPECT_EQ(loaded.image_size, cv::Size(640, 480));
  EXPECT_DOUBLE_EQ(loaded.camera_matrix(1, 1), 620.0);
  EXPECT_EQ(loaded.distortion_coefficients.rows, 1);
  EXPECT_DOUBLE_EQ(loaded.distortion_coefficients.at<double>(0, 1), 0.05);
}

TEST(CameraIntrinsicsTest, BadFilesAreNamedWithTheEntryAndWhatIsAllowed) {
  const std::string matrix =
      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 600., 0., 320., 0., 600., 240., "
      "0., 0., 1. ]\n";
  const std::string distortion =
      "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n";
  const std::string size = "image_width: 640\nimage_height: 480\n";
  const std::string path = TempFile("intrinsics_error.yaml").string();
  EXPECT_EQ(LoadError("%YAML:1.0\n" + distortion + size),
            path +
                ": missing 'camera_matrix' (an OpenCV calibration file has camera_matrix, distortion_coefficients, "
                "image_width and image_height)");
  EXPECT_EQ(
      LoadError(
          "%YAML:1.0\n" + matrix + size +
          "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 3\n   dt: d\n   data: [ 0., 0., 0. ]\n"),
      path + ": distortion_coefficients must be a vector of 4, 5, 8, 12 or 14 values, got 1x3");
  EXPECT_EQ(LoadError("%YAML:1.0\n" + matrix + distortion + "image_width: 0\nimage_height: 480\n"),
            path + ": image_width and image_height must be positive, got 0 x 480");
  std::string negative = matrix;
  negative.replace(negative.find("600."), 4, "-60.");
  EXPECT_NE(LoadError("%YAML:1.0\n" + negative + distortion + size).find("focal lengths must be positive"),
            std::string::npos);
  EXPECT_NE(LoadError("camera_matrix: [").find(path), std::string::npos);
  try {
    LoadCameraIntrinsics(TempFile("no_such_calibration.yaml"));
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("no_such_calibration.yaml"), std::string::npos);
  }
}

TEST(LensUndistortionTest, PointsRoundTripAndStraightLinesComeOutStraight) {
  const CameraIntrinsics intrinsics = testing_scene::Intrinsics();
  const LensUndistortion lens(intrinsics);
  std::vector<cv::Point2d> ideal;
  for (double x = -100; x <= 1380; x += 148) {
    for (double y = -50; y <= 770; y += 82) ideal.emplace_back(x, y);
  }
  const std::vector<cv::Point2d> back = lens.UndistortPoints(lens.DistortPoints(ideal));
  for (std::size_t i = 0; i < ideal.size(); ++i) EXPECT_LT(cv::norm(back[i] - ideal[i]), 1e-3) << ideal[i];

  // A straight line in the ideal image is curved in the camera image; undistorting the image
  // straightens it again.
  std::vector<cv::Point2d> line;
  for (double x = 100; x <= 1180; x += 10) line.emplace_back(x, 80.0);
  cv::Mat camera_image(intrinsics.image_size, CV_8UC1, cv::Scalar(0));
  for (const cv::Point2d& p : lens.DistortPoints(line)) {
    cv::circle(camera_image, cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))), 2,
               cv::Scalar(255), cv::FILLED);
  }
  const cv::Mat straight = lens.UndistortImage(camera_image);
  for (int x = 200; x <= 1080; x += 110) {
    double sum = 0, weight = 0;
    for (int y = 60; y < 100; ++y) {
      sum += y * straight.at<unsigned char>(y, x);
      weight += straight.at<unsigned char>(y, x);
    }
    ASSERT_GT(weight, 0) << "column " << x;
    EXPECT_NEAR(sum / weight, 80.0, 0.7) << "column " << x;
  }
}

}  // namespace
}  // namespace sam::bridge
