#include "robot_bridge/vision/apriltag_detector.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>
#include <regex>

#include "robot_bridge/config/config_error.h"
#include "robot_bridge/vision/room_frame.h"
#include "tests/robot_bridge/vision/synthetic_scene.h"

namespace sam::bridge {
namespace {

struct ExpectedTag {
  int id = 0;
  std::array<cv::Point2d, 4> corners_px;
};

// One tag a line: "id, (x y), (x y), (x y), (x y)", in the library's own pixel coordinates.
std::vector<ExpectedTag> ReadExpected(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  const std::regex line_pattern(
      R"(^(\d+), \(([-\d.]+) ([-\d.]+)\), \(([-\d.]+) ([-\d.]+)\), \(([-\d.]+) ([-\d.]+)\), \(([-\d.]+) ([-\d.]+)\)\s*$)");
  std::vector<ExpectedTag> tags;
  std::string line;
  while (std::getline(in, line)) {
    std::smatch match;
    if (!std::regex_match(line, match, line_pattern)) {
      ADD_FAILURE() << "unreadable line in " << path << ": " << line;
      continue;
    }
    ExpectedTag tag;
    tag.id = std::stoi(match[1]);
    for (int k = 0; k < 4; ++k) tag.corners_px[k] = {std::stod(match[2 + 2 * k]), std::stod(match[3 + 2 * k])};
    tags.push_back(tag);
  }
  return tags;
}

class RealPhotographTest : public testing::TestWithParam<std::string> {};

// Photographs of tag36h11 tags (NASA Swarmathon, CC BY-SA 2.0) with the detections the apriltag
// project expects (data/README.md): every expected tag is found, corners within half a pixel.
TEST_P(RealPhotographTest, FindsEveryExpectedTagWithItsCorners) {
  const std::string base = std::string(SAM_VISION_TEST_DATA) + "/" + GetParam();
  const cv::Mat image = cv::imread(base + ".jpg", cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << base;
  const std::vector<ExpectedTag> expected = ReadExpected(base + ".txt");
  ASSERT_FALSE(expected.empty());

  DetectorOptions options;
  options.decimate = 1.0;  // as the expectations were made
  options.refine_edges = false;
  AprilTagDetector detector(options);
  const std::vector<TagDetection> found = detector.Detect(image);
  EXPECT_EQ(found.size(), expected.size());
  for (const ExpectedTag& tag : expected) {
    double best_px = 1e9;
    for (const TagDetection& detection : found) {
      if (detection.id != tag.id) continue;
      double worst_px = 0;
      for (int k = 0; k < 4; ++k) {
        // Our corners place pixel centres at integers; the library's at +0.5.
        const cv::Point2d ours = detection.corners_px[k] + cv::Point2d(0.5, 0.5);
        worst_px = std::max(worst_px, cv::norm(ours - tag.corners_px[k]));
      }
      best_px = std::min(best_px, worst_px);
    }
    EXPECT_LT(best_px, 0.5) << "tag " << tag.id << " with corner 0 at " << tag.corners_px[0];
  }
  for (const TagDetection& detection : found) {
    EXPECT_LE(detection.hamming, 2);  // small, worn tags in these photographs need a bit or two corrected
    EXPECT_GT(detection.decision_margin, 0.0);
    const cv::Point2d mean =
        (detection.corners_px[0] + detection.corners_px[1] + detection.corners_px[2] + detection.corners_px[3]) * 0.25;
    EXPECT_LT(cv::norm(mean - detection.center_px), 3.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Swarmathon, RealPhotographTest,
                         testing::Values("33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c",
                                         "34139872896_defdb2f8d9_c"));

// The documented corner order: bottom-left, bottom-right, top-right, top-left of the printed tag.
TEST(AprilTagDetectorTest, CornersComeInTheDocumentedOrder) {
  const TagFamily family("tag36h11");
  cv::Mat tag;
  cv::resize(family.TagImage(42), tag, cv::Size(), 20, 20, cv::INTER_NEAREST);  // 200 px, black square 160 px
  cv::Mat page(400, 400, CV_8UC1, cv::Scalar(255));
  tag.copyTo(page(cv::Rect(100, 100, 200, 200)));
  AprilTagDetector detector({});
  const std::vector<TagDetection> found = detector.Detect(page);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 42);
  // The black square spans pixels 120..279: its outer corners lie half a pixel outside those centres.
  const cv::Point2d expected[4] = {{119.5, 279.5}, {279.5, 279.5}, {279.5, 119.5}, {119.5, 119.5}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT(cv::norm(found[0].corners_px[k] - expected[k]), 0.3)
        << "corner " << k << " at " << found[0].corners_px[k];
  }
  EXPECT_LT(cv::norm(found[0].center_px - cv::Point2d(199.5, 199.5)), 0.3);
}

TEST(AprilTagDetectorTest, FindsTheSyntheticTableTagsWithTheRightIdsAndAnotherFamily) {
  TagLayout layout = testing_scene::Layout();
  const CameraIntrinsics intrinsics = testing_scene::Intrinsics();
  SyntheticTabletopCamera camera(intrinsics, testing_scene::Pose(), testing_scene::Room(), layout);
  AprilTagDetector detector({});
  const auto found =
      detector.Detect(camera.Render(sim::Pose2{0.1, 0.0, 0.5}, {{21, {-0.2, 0.1, 0}}, {25, {0.2, -0.1, 1}}}));
  std::vector<int> ids;
  for (const TagDetection& d : found) ids.push_back(d.id);
  EXPECT_EQ(ids, (std::vector<int>{0, 1, 2, 3, 10, 21, 25}));
  for (const TagDetection& d : found) {
    if (d.id > 3) continue;
    const auto corners = CornerTagRoomCorners(*layout.FindCorner(d.id));
    for (int k = 0; k < 4; ++k) {
      const cv::Point2d truth = camera.ProjectToImage({corners[k].x_m, corners[k].y_m, 0});
      EXPECT_LT(cv::norm(d.corners_px[k] - truth), 0.4) << "tag " << d.id << " corner " << k;
    }
  }

  layout.family = "tag25h9";
  SyntheticTabletopCamera other(intrinsics, testing_scene::Pose(), testing_scene::Room(), layout);
  DetectorOptions options;
  options.family = "tag25h9";
  AprilTagDetector tag25(options);
  EXPECT_EQ(tag25.Detect(other.Render(std::nullopt, {})).size(), 4u);
  EXPECT_TRUE(detector.Detect(other.Render(std::nullopt, {})).empty());
}

TEST(AprilTagDetectorTest, RefusesImpossibleOptionsNamingThem) {
  auto error_of = [](DetectorOptions options) -> std::string {
    try {
      AprilTagDetector detector(options);
    } catch (const ConfigError& error) {
      return error.what();
    }
    return "";
  };
  EXPECT_EQ(error_of({.decimate = 0.5}), "detector decimate must be a number >= 1, got 0.5");
  EXPECT_EQ(error_of({.threads = 0}), "detector threads must be in [1, 64], got 0");
  EXPECT_EQ(error_of({.blur_sigma_px = -1}), "detector blur_sigma_px must be >= 0, got -1");
  EXPECT_EQ(error_of({.max_hamming_bits = 4}), "detector max_hamming_bits must be in [0, 3], got 4");
  EXPECT_NE(error_of({.family = "tag36h1"}).find("unknown tag family 'tag36h1' (did you mean 'tag36h11'?)"),
            std::string::npos);
}

}  // namespace
}  // namespace sam::bridge
