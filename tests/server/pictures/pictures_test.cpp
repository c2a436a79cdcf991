// What the pictures draw at known places: the scene's colours at the robot, a cube, the
// receptacle, an obstacle, the path, the floor and the margin; the state pictures' sizes and
// colours; PNG bytes; files written whole.
#include "server/pictures/pictures.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace sam::pictures {
namespace {

namespace fs = std::filesystem;

// BGR colours of ScenePicture.
const cv::Vec3b kMargin(200, 200, 200), kFloor(250, 250, 250), kReceptacle(89, 87, 255), kObstacle(120, 120, 120),
    kCube(72, 201, 237), kPath(167, 121, 78), kRobotBody(70, 70, 70), kBlade(40, 40, 220);

// SmallEmpty's 1 x 0.5 m room: a receptacle in the top right corner, a cube, a removed cube, a
// square obstacle, and the robot at the centre facing +x.
sim::SceneSnapshot KnownScene() {
  sim::SceneSnapshot scene;
  scene.room_length_m = 1.0;
  scene.room_width_m = 0.5;
  scene.receptacle_center_m = {0.4, 0.15};
  scene.receptacle_width_m = 0.15;
  scene.robot = {0.0, 0.0, 0.0};
  scene.cubes = {{{-0.3, 0.1, 0.3}, 0.022, false}, {{-0.3, -0.15, 0.0}, 0.022, true}};
  scene.obstacles = {{{{0.2, -0.2}, {0.3, -0.2}, {0.3, -0.1}, {0.2, -0.1}}}};
  return scene;
}

// The picture's pixel at room position (x, y): 400 px/m and a 0.05 m margin.
cv::Vec3b At(const cv::Mat& picture, double x_m, double y_m) {
  const int col = static_cast<int>(std::lround((x_m + 0.5 + 0.05) * 400));
  const int row = static_cast<int>(std::lround((0.25 + 0.05 - y_m) * 400));
  return picture.at<cv::Vec3b>(row, col);
}

TEST(ScenePicture, TheRoomIsDrawnWithTheMarginAtEvenSize) {
  const cv::Mat picture = ScenePicture(KnownScene(), {});
  // (1 + 2 * 0.05) m by (0.5 + 2 * 0.05) m at 400 px/m, rounded up to even.
  EXPECT_EQ(picture.cols % 2, 0);
  EXPECT_EQ(picture.rows % 2, 0);
  EXPECT_GE(picture.cols, 440);
  EXPECT_LE(picture.cols, 442);
  EXPECT_GE(picture.rows, 240);
  EXPECT_LE(picture.rows, 242);
  EXPECT_EQ(picture.type(), CV_8UC3);
  const cv::Mat odd = ScenePicture(KnownScene(), {}, 101);  // 111.1 x 60.6 px, rounded up to even
  EXPECT_EQ(odd.cols, 112);
  EXPECT_EQ(odd.rows, 62);
}

TEST(ScenePicture, EachThingHasItsColourWhereItIs) {
  const cv::Mat picture = ScenePicture(KnownScene(), {{-0.4, -0.2}, {-0.1, -0.2}});
  EXPECT_EQ(picture.at<cv::Vec3b>(3, 3), kMargin);
  EXPECT_EQ(At(picture, -0.45, 0.2), kFloor);
  EXPECT_EQ(At(picture, 0.4, 0.15), kReceptacle);
  EXPECT_EQ(At(picture, 0.45, 0.2), kReceptacle);  // its corner, 0.075 m from the centre
  EXPECT_EQ(At(picture, 0.25, -0.15), kObstacle);
  EXPECT_EQ(At(picture, -0.3, 0.1), kCube);
  EXPECT_EQ(At(picture, -0.3, -0.15), kFloor);     // a removed cube is not drawn
  EXPECT_EQ(At(picture, -0.25, -0.2), kPath);      // half way along the path
  EXPECT_EQ(At(picture, 0.02, 0.0), kRobotBody);   // the base box ahead of the origin
  EXPECT_EQ(At(picture, -0.03, 0.0), kRobotBody);  // the cylinder behind it
  EXPECT_EQ(At(picture, 0.0565, 0.0), kBlade);     // the blade at the front edge
  EXPECT_EQ(At(picture, 0.1, 0.0), kFloor);
}

TEST(ScenePicture, TheRobotTurnsWithItsHeading) {
  sim::SceneSnapshot scene = KnownScene();
  scene.robot = {0.0, 0.0, std::numbers::pi / 2};  // facing +y
  const cv::Mat picture = ScenePicture(scene, {});
  EXPECT_EQ(At(picture, 0.0, 0.0565), kBlade);
  EXPECT_EQ(At(picture, 0.0, 0.02), kRobotBody);
  EXPECT_EQ(At(picture, 0.0565, 0.0), kFloor);  // where the blade was
}

// Two channels: channel 0 rising along each row (0 .. 0.95), channel 1 one hot pixel.
sim::Observation TwoChannelState() {
  sim::Observation state;
  state.channels = 2;
  state.height = 96;
  state.width = 96;
  state.data.assign(2 * 96 * 96, 0.0f);
  for (int i = 0; i < 96; ++i) {
    for (int j = 0; j < 96; ++j) state.data[i * 96 + j] = j / 100.0f;
  }
  state.data[96 * 96 + 10 * 96 + 20] = 1.0f;
  return state;
}

TEST(ChannelPicture, EachStatePixelIsAScaledBlockInJetFromBlueToRed) {
  const cv::Mat picture = ChannelPicture(TwoChannelState(), 0, std::nullopt, 3);
  EXPECT_EQ(picture.cols, 96 * 3);
  EXPECT_EQ(picture.rows, 96 * 3);
  const cv::Vec3b low = picture.at<cv::Vec3b>(0, 0), high = picture.at<cv::Vec3b>(0, 95 * 3 + 2);
  EXPECT_GT(low[0], low[2]);    // the channel's minimum is blue
  EXPECT_GT(high[2], high[0]);  // its maximum red
  for (int dr = 0; dr < 3; ++dr) {
    for (int dc = 0; dc < 3; ++dc)
      EXPECT_EQ(picture.at<cv::Vec3b>(5 * 3 + dr, 40 * 3 + dc), picture.at<cv::Vec3b>(15, 120));
  }
  // The hot pixel of channel 1 is red in its block, the rest blue.
  const cv::Mat hot = ChannelPicture(TwoChannelState(), 1, std::nullopt, 2);
  const cv::Vec3b spot = hot.at<cv::Vec3b>(10 * 2 + 1, 20 * 2 + 1), rest = hot.at<cv::Vec3b>(50, 50);
  EXPECT_GT(spot[2], spot[0]);
  EXPECT_GT(rest[0], rest[2]);
}

TEST(ChannelPicture, TheChosenActionIsCircledAndABadChannelNamed) {
  const sim::Observation state = TwoChannelState();
  const cv::Mat plain = ChannelPicture(state, 1, std::nullopt, 3);
  const cv::Mat marked = ChannelPicture(state, 1, ActionPixel{50, 50}, 3);
  // The circle of radius 9 px around the block's centre (151, 151); the far corner untouched.
  EXPECT_NE(marked.at<cv::Vec3b>(151, 151 + 9), plain.at<cv::Vec3b>(151, 151 + 9));
  EXPECT_EQ(marked.at<cv::Vec3b>(151, 151), plain.at<cv::Vec3b>(151, 151));
  EXPECT_EQ(marked.at<cv::Vec3b>(0, 0), plain.at<cv::Vec3b>(0, 0));
  try {
    ChannelPicture(state, 2);
    FAIL() << "channel 2 of a 2-channel state was drawn";
  } catch (const std::out_of_range& error) {
    EXPECT_NE(std::string(error.what()).find("channel 2 of a state with 2 channels"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(ChannelPicture(state, -1), std::out_of_range);
}

TEST(StatePicture, ChannelsSideBySideUnderTheirTitles) {
  const sim::Observation state = TwoChannelState();
  const cv::Mat picture = StatePicture(state, {"overhead_map", "robot"}, std::nullopt, 3);
  EXPECT_EQ(picture.rows, 96 * 3 + 18);     // a title row above the tiles
  EXPECT_EQ(picture.cols, 2 * 96 * 3 + 4);  // a 4 px gap between them
  const cv::Mat tile0 = ChannelPicture(state, 0, std::nullopt, 3), tile1 = ChannelPicture(state, 1, std::nullopt, 3);
  // Below the titles' descenders each tile is its ChannelPicture.
  EXPECT_EQ(cv::norm(picture(cv::Rect(0, 18 + 4, 288, 284)), tile0(cv::Rect(0, 4, 288, 284)), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(picture(cv::Rect(292, 18 + 4, 288, 284)), tile1(cv::Rect(0, 4, 288, 284)), cv::NORM_INF), 0.0);
  EXPECT_EQ(picture.at<cv::Vec3b>(100, 289), cv::Vec3b(40, 40, 40));  // the gap
}

TEST(QValuePicture, AQValuePerPixelOverTheOverheadChannel) {
  const sim::Observation state = TwoChannelState();
  std::vector<float> q(96 * 96, 0.0f);
  q[30 * 96 + 60] = 5.0f;
  const cv::Mat picture = QValuePicture(state, q, std::nullopt, 4);
  EXPECT_EQ(picture.cols, 96 * 4);
  EXPECT_EQ(picture.rows, 96 * 4);
  const cv::Vec3b best = picture.at<cv::Vec3b>(30 * 4 + 2, 60 * 4 + 2),
                  other = picture.at<cv::Vec3b>(30 * 4 + 2, 61 * 4 + 2);
  EXPECT_GT(best[2], best[0]);
  EXPECT_GT(other[0], other[2]);
  try {
    QValuePicture(state, std::vector<float>(10), std::nullopt);
    FAIL() << "10 Q values for a 96x96 state were drawn";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("10 Q values for a 96x96 state"), std::string::npos) << error.what();
  }
}

TEST(StateBesideQValuePicture, TheStateInTheAuthorsColoursBesideItsQValues) {
  sim::Observation state = TwoChannelState();
  state.data[5 * 96 + 7] = 1.0f;  // the overhead channel's one full-class pixel
  const std::vector<float> q(96 * 96, 1.0f);
  const cv::Mat picture = StateBesideQValuePicture(state, q, std::nullopt, 3);
  EXPECT_EQ(picture.cols, 2 * 96 * 3);
  EXPECT_EQ(picture.rows, 96 * 3);
  // Green = the overhead map (x255), red = the robot channel (its range), blue = the last
  // channel (here the robot channel too).
  const cv::Vec3b hot = picture.at<cv::Vec3b>(10 * 3 + 1, 20 * 3 + 1);
  EXPECT_EQ(hot[2], 255);
  EXPECT_EQ(hot[0], 255);
  EXPECT_EQ(picture.at<cv::Vec3b>(5 * 3 + 1, 7 * 3 + 1)[1], 255);
  EXPECT_EQ(picture.at<cv::Vec3b>(50, 0), cv::Vec3b(0, 0, 0));  // overhead 0, robot 0
}

TEST(Pictures, PngBytesDecodeToTheSameImage) {
  const cv::Mat picture = ScenePicture(KnownScene(), {});
  const std::vector<unsigned char> png = EncodePng(picture);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(std::string(png.begin(), png.begin() + 4), "\x89PNG");
  const cv::Mat decoded = cv::imdecode(png, cv::IMREAD_COLOR);
  EXPECT_EQ(cv::norm(decoded, picture, cv::NORM_INF), 0.0);
}

TEST(Pictures, WriteImageLeavesTheWholeFileAndNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / ("sam_pictures_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const cv::Mat picture = ScenePicture(KnownScene(), {});
  WriteImage((dir / "scene.png").string(), picture);
  const cv::Mat read = cv::imread((dir / "scene.png").string(), cv::IMREAD_COLOR);
  EXPECT_EQ(cv::norm(read, picture, cv::NORM_INF), 0.0);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
  try {
    WriteImage((dir / "missing" / "scene.png").string(), picture);
    FAIL() << "an image was written into a missing folder";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("missing"), std::string::npos) << error.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sam::pictures
