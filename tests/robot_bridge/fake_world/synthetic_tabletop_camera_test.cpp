#include "robot_bridge/fake_world/synthetic_tabletop_camera.h"

#include <gtest/gtest.h>

#include <ctime>

#include "tests/robot_bridge/vision/synthetic_scene.h"

namespace sam::bridge {
namespace {

TEST(SyntheticTabletopCameraTest, TheSameSeedGivesTheSameImagesAndNoiseDiffersFrameToFrame) {
  const TagLayout layout = testing_scene::Layout();
  const std::map<int, sim::Pose2> cubes{{20, {0.1, 0.1, 0.2}}};
  SyntheticTabletopCamera a(testing_scene::Intrinsics(), testing_scene::Pose(), testing_scene::Room(), layout);
  SyntheticTabletopCamera b(testing_scene::Intrinsics(), testing_scene::Pose(), testing_scene::Room(), layout);
  const cv::Mat first = a.Render(sim::Pose2{}, cubes);
  EXPECT_EQ(first.size(), cv::Size(1280, 720));
  EXPECT_EQ(first.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(first, b.Render(sim::Pose2{}, cubes), cv::NORM_INF), 0.0);
  const cv::Mat second = a.Render(sim::Pose2{}, cubes);
  EXPECT_GT(cv::norm(first, second, cv::NORM_INF), 0.0);
  EXPECT_LT(cv::norm(first, second, cv::NORM_L1) / first.total() / 3, 6.0);  // noise, not a different scene
}

TEST(SyntheticTabletopCameraTest, DrawsTheReceptacleTintAndTheThingsWhereTheyAre) {
  const TagLayout layout = testing_scene::Layout();
  SyntheticTabletopCamera camera(testing_scene::Intrinsics(), testing_scene::Pose(), testing_scene::Room(), layout,
                                 SyntheticCameraOptions{.noise_std = 0});
  const cv::Mat empty = camera.Render(std::nullopt, {});
  const sim::Vec2 receptacle = testing_scene::Room().receptacle_center_m;
  const cv::Point2d r = camera.ProjectToImage({receptacle.x_m, receptacle.y_m, 0});
  const cv::Vec3b tint = empty.at<cv::Vec3b>(cv::Point(r));
  EXPECT_GT(tint[1], tint[2] + 30) << "the receptacle is tinted green";
  const cv::Point2d floor = camera.ProjectToImage({0, 0, 0});
  const cv::Point2d cube_top = camera.ProjectToImage({0.0, 0.0, layout.cubes.height_m});
  const cv::Mat with_cube = camera.Render(std::nullopt, {{20, {0.0, 0.0, 0.0}}});
  EXPECT_GT(cv::norm(with_cube(cv::Rect(cv::Point(cube_top) - cv::Point(30, 30), cv::Size(60, 60))),
                     empty(cv::Rect(cv::Point(cube_top) - cv::Point(30, 30), cv::Size(60, 60))), cv::NORM_INF),
            100.0);
  EXPECT_EQ(cv::norm(with_cube(cv::Rect(0, 0, 100, 100)), empty(cv::Rect(0, 0, 100, 100)), cv::NORM_INF), 0.0);
  EXPECT_NE(floor, cube_top);
}

// The fake world renders every frame at the camera's full size. The processor time per frame is
// printed for docs/BENCHMARKS.md, not checked: a timed assertion fails on a slow or sanitized
// build without anything being wrong.
TEST(SyntheticTabletopCameraTest, RendersEveryFrameAtTheCamerasFullSize) {
  const TagLayout layout = testing_scene::Layout();
  SyntheticTabletopCamera camera(testing_scene::Intrinsics(), testing_scene::Pose(), testing_scene::Room(), layout);
  std::map<int, sim::Pose2> cubes;
  for (int id = 20; id < 30; ++id) cubes.emplace(id, sim::Pose2{-0.35 + 0.07 * (id - 20), 0.1, 0.1 * id});
  camera.Render(sim::Pose2{}, cubes);
  const std::clock_t start = std::clock();
  constexpr int kFrames = 5;
  for (int i = 0; i < kFrames; ++i) {
    const cv::Mat frame = camera.Render(sim::Pose2{0.01 * i, 0, 0}, cubes);
    ASSERT_EQ(frame.size(), testing_scene::Intrinsics().image_size);
    ASSERT_EQ(frame.type(), CV_8UC3);
  }
  const double per_frame_ms = 1000.0 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC / kFrames;
  std::printf("%.1f ms of processor time per %dx%d frame\n", per_frame_ms, testing_scene::Intrinsics().image_size.width,
              testing_scene::Intrinsics().image_size.height);
}

}  // namespace
}  // namespace sam::bridge
