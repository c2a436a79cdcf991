#include "robot_bridge/vision/room_frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "robot_bridge/vision/apriltag_detector.h"
#include "robot_bridge/vision/lens_undistortion.h"
#include "tests/robot_bridge/vision/synthetic_scene.h"

namespace sam::bridge {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<TagDetection> Undistorted(const std::vector<TagDetection>& detections, const LensUndistortion& lens) {
  std::vector<TagDetection> ideal = detections;
  for (TagDetection& detection : ideal) {
    const std::vector<cv::Point2d> corners(detection.corners_px.begin(), detection.corners_px.end());
    const std::vector<cv::Point2d> fixed = lens.UndistortPoints(corners);
    std::copy(fixed.begin(), fixed.end(), detection.corners_px.begin());
  }
  return ideal;
}

const TagDetection* Find(const std::vector<TagDetection>& detections, int id) {
  for (const TagDetection& detection : detections) {
    if (detection.id == id) return &detection;
  }
  return nullptr;
}

double HeadingError_deg(double a_rad, double b_rad) {
  return std::abs(sim::HeadingDifference(a_rad, b_rad)) * 180 / kPi;
}

TEST(RoomFrameTest, CornerTagCornersFollowTheDetectorOrderAndRotation) {
  const CornerTag tag{7, 0.1, {1.0, 2.0}, kPi / 2};
  const auto corners = CornerTagRoomCorners(tag);
  // Rotated a quarter turn: the printed bottom-left corner lies at +x, -y of the centre.
  EXPECT_NEAR(corners[0].x_m, 1.05, 1e-12);
  EXPECT_NEAR(corners[0].y_m, 1.95, 1e-12);
  EXPECT_NEAR(corners[2].x_m, 0.95, 1e-12);
  EXPECT_NEAR(corners[2].y_m, 2.05, 1e-12);
}

TEST(RoomFrameTest, RobotOffsetAndRotationInvertEachOther) {
  const RobotTag tag{3, 0.04, 0.07, {-0.02, 0.01}, 0.4};
  const sim::Pose2 robot{0.3, -0.1, 2.9};
  const sim::Pose2 back = RobotPoseFromTag(TagPoseOnRobot(robot, tag), tag);
  EXPECT_NEAR(back.x_m, robot.x_m, 1e-12);
  EXPECT_NEAR(back.y_m, robot.y_m, 1e-12);
  EXPECT_NEAR(sim::HeadingDifference(back.heading_rad, robot.heading_rad), 0.0, 1e-12);
}

TEST(RoomFrameTest, TooFewCornerTagsOrABadFitIsRefusedWithTheReason) {
  const TagLayout layout = testing_scene::Layout();
  const CameraIntrinsics intrinsics = testing_scene::Intrinsics();
  SyntheticTabletopCamera camera(intrinsics, testing_scene::Pose(), testing_scene::Room(), layout);
  AprilTagDetector detector({});
  const LensUndistortion lens(intrinsics);
  std::vector<TagDetection> ideal = Undistorted(detector.Detect(camera.Render(std::nullopt, {})), lens);
  ASSERT_EQ(ideal.size(), 4u);
  std::string why;
  ASSERT_TRUE(RoomFrame::Fit(ideal, layout, intrinsics.camera_matrix, {}, &why).has_value()) << why;

  std::vector<TagDetection> two(ideal.begin(), ideal.begin() + 2);
  EXPECT_FALSE(RoomFrame::Fit(two, layout, intrinsics.camera_matrix, {}, &why).has_value());
  EXPECT_EQ(why, "2 corner tags seen, at least 3 needed");

  TagLayout moved = layout;
  moved.corners[2].center_m.x_m += 0.05;  // mismeasured by 5 cm
  EXPECT_FALSE(RoomFrame::Fit(ideal, moved, intrinsics.camera_matrix, {}, &why).has_value());
  EXPECT_NE(why.find("a corner tag moved or its position is mismeasured"), std::string::npos) << why;
}

// The accuracy bar: robot and cube poses within 2 mm and 1 degree of the truth anywhere on
// the table, through lens distortion, blur and noise.
TEST(RoomFrameTest, PosesAcrossTheTableAreWithinTwoMillimetresAndOneDegree) {
  const TagLayout layout = testing_scene::Layout();
  const CameraIntrinsics intrinsics = testing_scene::Intrinsics();
  SyntheticCameraOptions options;
  options.noise_std = 3.0;
  options.blur_sigma_px = 0.8;
  options.seed = 7;
  SyntheticTabletopCamera camera(intrinsics, testing_scene::Pose(), testing_scene::Room(), layout, options);
  AprilTagDetector detector({});
  const LensUndistortion lens(intrinsics);

  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> x(-0.40, 0.40), y(-0.17, 0.17), heading(-kPi, kPi);
  double worst_position_mm = 0, worst_heading_deg = 0, worst_camera_mm = 0;
  int measured = 0;
  for (int frame = 0; frame < 24; ++frame) {
    const sim::Pose2 robot{x(random), y(random), heading(random)};
    std::map<int, sim::Pose2> cubes;
    for (int id = 20; id < 23; ++id) {
      sim::Pose2 cube{x(random), y(random), heading(random)};
      if (sim::Distance(cube.position(), robot.position()) < 0.12) continue;
      bool clear = true;
      for (const auto& [other_id, other] : cubes)
        clear = clear && sim::Distance(cube.position(), other.position()) > 0.07;
      if (clear) cubes.emplace(id, cube);
    }
    const std::vector<TagDetection> ideal = Undistorted(detector.Detect(camera.Render(robot, cubes)), lens);
    std::string why;
    const auto frame_fit = RoomFrame::Fit(ideal, layout, intrinsics.camera_matrix, {}, &why);
    ASSERT_TRUE(frame_fit.has_value()) << why;
    const cv::Point3d eye = frame_fit->camera_position_m();
    const cv::Vec3d truth_eye = -(testing_scene::Pose().rotation.t() * testing_scene::Pose().translation_m);
    worst_camera_mm = std::max(worst_camera_mm, 1000 * cv::norm(cv::Vec3d(eye.x, eye.y, eye.z) - truth_eye));

    const TagDetection* robot_tag = Find(ideal, layout.robot.id);
    ASSERT_NE(robot_tag, nullptr) << "robot at " << robot.x_m << ", " << robot.y_m;
    const sim::Pose2 found =
        RobotPoseFromTag(TagPoseOnPlane(*frame_fit, *robot_tag, layout.robot.size_m, layout.robot.height_m).pose,
                         layout.robot);
    worst_position_mm = std::max(worst_position_mm, 1000 * sim::Distance(found.position(), robot.position()));
    worst_heading_deg = std::max(worst_heading_deg, HeadingError_deg(found.heading_rad, robot.heading_rad));
    ++measured;
    for (const auto& [id, truth] : cubes) {
      const TagDetection* tag = Find(ideal, id);
      ASSERT_NE(tag, nullptr) << "cube " << id << " at " << truth.x_m << ", " << truth.y_m;
      const TagPlanePose pose = TagPoseOnPlane(*frame_fit, *tag, layout.cubes.size_m, layout.cubes.height_m);
      EXPECT_NEAR(pose.size_ratio, 1.0, 0.02);
      worst_position_mm = std::max(worst_position_mm, 1000 * sim::Distance(pose.pose.position(), truth.position()));
      worst_heading_deg = std::max(worst_heading_deg, HeadingError_deg(pose.pose.heading_rad, truth.heading_rad));
      ++measured;
    }
  }
  EXPECT_GE(measured, 60);
  EXPECT_LT(worst_position_mm, 2.0);
  EXPECT_LT(worst_heading_deg, 1.0);
  EXPECT_LT(worst_camera_mm, 10.0);
  RecordProperty("worst_position_mm", std::to_string(worst_position_mm));
  RecordProperty("worst_heading_deg", std::to_string(worst_heading_deg));
  std::printf("measured %d poses: worst %.3f mm, %.3f deg; camera centre within %.2f mm\n", measured, worst_position_mm,
              worst_heading_deg, worst_camera_mm);
}

// A tag 7 cm up, taken as lying on the floor, lands centimetres away (away from the camera's
// foot); cut with its own plane it lands on the truth.
TEST(RoomFrameTest, HeightCorrectionMovesRaisedTagsOntoTheirTruePosition) {
  const TagLayout layout = testing_scene::Layout();
  const CameraIntrinsics intrinsics = testing_scene::Intrinsics();
  SyntheticCameraOptions options;
  options.noise_std = 0;
  SyntheticTabletopCamera camera(intrinsics, testing_scene::Pose(), testing_scene::Room(), layout, options);
  AprilTagDetector detector({});
  const LensUndistortion lens(intrinsics);
  const sim::Pose2 robot{0.35, 0.15, 0.3};
  const std::vector<TagDetection> ideal = Undistorted(detector.Detect(camera.Render(robot, {})), lens);
  const auto frame = RoomFrame::Fit(ideal, layout, intrinsics.camera_matrix, {});
  ASSERT_TRUE(frame.has_value());
  const TagDetection* tag = Find(ideal, layout.robot.id);
  ASSERT_NE(tag, nullptr);
  const sim::Pose2 truth = TagPoseOnRobot(robot, layout.robot);
  const TagPlanePose on_floor = TagPoseOnPlane(*frame, *tag, layout.robot.size_m, 0.0);
  const TagPlanePose corrected = TagPoseOnPlane(*frame, *tag, layout.robot.size_m, layout.robot.height_m);
  const double floor_error_m = sim::Distance(on_floor.pose.position(), truth.position());
  EXPECT_GT(floor_error_m, 0.02);
  EXPECT_GT(on_floor.size_ratio, 1.05);  // a raised tag looks bigger than it is
  EXPECT_LT(sim::Distance(corrected.pose.position(), truth.position()), 0.001);
  EXPECT_NEAR(corrected.size_ratio, 1.0, 0.01);

  // The cut with z = h follows the ray: a pixel at the camera's foot does not move.
  const cv::Point3d eye = frame->camera_position_m();
  const cv::Point2d foot = frame->ImageFromFloor({eye.x, eye.y});
  const sim::Vec2 raised = frame->PlaneFromImage(foot, 0.3);
  EXPECT_NEAR(raised.x_m, eye.x, 1e-6);
  EXPECT_NEAR(raised.y_m, eye.y, 1e-6);
  const cv::Point2d back = frame->ImageFromRoom({0.2, -0.1, 0.07});
  const sim::Vec2 again = frame->PlaneFromImage(back, 0.07);
  EXPECT_NEAR(again.x_m, 0.2, 2e-4);
  EXPECT_NEAR(again.y_m, -0.1, 2e-4);
}

}  // namespace
}  // namespace sam::bridge
