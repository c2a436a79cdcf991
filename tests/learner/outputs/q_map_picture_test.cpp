// The state beside its Q-value map as PNG bytes: its size, the chosen pixel ringed where the
// action says, and the file it is written to.
#include "learner/outputs/q_map_picture.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

sim::Observation FlatState() {
  sim::Observation state;
  state.channels = 4;
  state.height = 96;
  state.width = 96;
  state.data.assign(4 * 96 * 96, 0.0f);
  return state;
}

cv::Mat Decoded(const Picture& picture) { return cv::imdecode(picture.png, cv::IMREAD_COLOR); }

// Pixels that are not black within 12 px of (x, y).
int LitPixelsAround(const cv::Mat& image, int x, int y) {
  int lit = 0;
  for (int row = y - 12; row <= y + 12; ++row) {
    for (int col = x - 12; col <= x + 12; ++col) lit += image.at<cv::Vec3b>(row, col) != cv::Vec3b(0, 0, 0);
  }
  return lit;
}

TEST(QMapPicture, TheStateBesideTheQMapAtTheScaleWithTheChosenPixelRinged) {
  const std::vector<float> q(96 * 96, 0.0f);
  const Picture picture = StateAndQMapPicture(FlatState(), q, 10 * 96 + 20, 3);
  EXPECT_EQ(picture.height, 96 * 3);
  EXPECT_EQ(picture.width, 2 * 96 * 3);
  EXPECT_EQ(picture.channels, 3);
  const cv::Mat image = Decoded(picture);
  ASSERT_EQ(image.rows, picture.height);
  ASSERT_EQ(image.cols, picture.width);
  // Action 10 * 96 + 20 is row 10, column 20: a ring of radius 9 px around (61, 31) on the
  // state; a flat state is black elsewhere.
  EXPECT_GT(LitPixelsAround(image, 61, 31), 0);
  EXPECT_EQ(image.at<cv::Vec3b>(31, 61), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(image.at<cv::Vec3b>(200, 200), cv::Vec3b(0, 0, 0));
  const Picture elsewhere = StateAndQMapPicture(FlatState(), q, 50 * 96 + 50, 3);
  EXPECT_EQ(LitPixelsAround(Decoded(elsewhere), 61, 31), 0);
  EXPECT_GT(LitPixelsAround(Decoded(elsewhere), 151, 151), 0);
}

TEST(QMapPicture, WrittenAsThePngBytesAndAMissingFolderNamed) {
  const Picture picture = StateAndQMapPicture(FlatState(), std::vector<float>(96 * 96, 0.5f), 0, 2);
  const fs::path dir = fs::temp_directory_path() / ("sam_q_map_picture_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path path = dir / "q_map.png";
  WritePicture(picture, path.string());
  EXPECT_EQ(fs::file_size(path), picture.png.size());
  EXPECT_EQ(cv::imread(path.string()).cols, 2 * 96 * 2);
  const std::string missing = (dir / "missing" / "q_map.png").string();
  try {
    WritePicture(picture, missing);
    FAIL() << "a picture was written into a missing folder";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(missing), std::string::npos) << error.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sam::learner
