#include "robot_bridge/vision/scene_tracker.h"

#include <gtest/gtest.h>

#include "robot_bridge/config/config_error.h"
#include "robot_bridge/vision/vision_errors.h"
#include "tests/robot_bridge/vision/synthetic_scene.h"

namespace sam::bridge {
namespace {

constexpr double kFrame_s = 1.0 / 30;

class SceneTrackerTest : public testing::Test {
 protected:
  SceneTrackerTest()
      : layout_(testing_scene::Layout()),
        intrinsics_(testing_scene::Intrinsics()),
        camera_(intrinsics_, testing_scene::Pose(), testing_scene::Room(), layout_,
                SyntheticCameraOptions{.noise_std = 3.0, .seed = 3}) {}

  TrackerOptions Options() const {
    TrackerOptions options;
    const TabletopRoom room = testing_scene::Room();
    options.receptacle =
        ReceptacleRegion{room.receptacle_center_m, room.receptacle_width_m / 2, room.receptacle_width_m / 2};
    return options;
  }

  TagLayout layout_;
  CameraIntrinsics intrinsics_;
  SyntheticTabletopCamera camera_;
};

TEST_F(SceneTrackerTest, AStillSceneGivesSteadyPosesDespiteSensorNoise) {
  SceneTracker tracker(layout_, intrinsics_, Options());
  const sim::Pose2 robot{-0.2, 0.05, 1.2};
  const std::map<int, sim::Pose2> cubes{{20, {0.15, -0.1, 0.3}}, {24, {-0.05, 0.12, -2.0}}};
  std::optional<TrackedScene> previous;
  int changed = 0;
  for (int frame = 0; frame < 12; ++frame) {
    const TrackedScene scene = tracker.Update(camera_.Render(robot, cubes), frame * kFrame_s);
    ASSERT_TRUE(scene.has_room_frame);
    ASSERT_TRUE(scene.robot.has_value()) << "frame " << frame;
    ASSERT_EQ(scene.cubes.size(), 2u);
    EXPECT_LT(sim::Distance(scene.robot->position(), robot.position()), 0.002);
    EXPECT_LT(sim::Distance(scene.cubes.at(24).position(), cubes.at(24).position()), 0.002);
    if (previous && (*previous->robot != *scene.robot || previous->cubes != scene.cubes)) ++changed;
    previous = scene;
  }
  EXPECT_EQ(changed, 0) << "sub-millimetre jitter should stay inside the deadband";
}

TEST_F(SceneTrackerTest, FollowsAMovingRobotAndRejectsAnImpossibleJumpUntilItPersists) {
  SceneTracker tracker(layout_, intrinsics_, Options());
  sim::Pose2 robot{-0.3, -0.1, 0.4};
  double stamp_s = 0;
  for (int frame = 0; frame < 15; ++frame, stamp_s += kFrame_s) {
    robot.x_m += 0.1 * kFrame_s * std::cos(robot.heading_rad);  // 10 cm/s
    robot.y_m += 0.1 * kFrame_s * std::sin(robot.heading_rad);
    const TrackedScene scene = tracker.Update(camera_.Render(robot, {}), stamp_s);
    ASSERT_TRUE(scene.robot.has_value());
    EXPECT_LT(sim::Distance(scene.robot->position(), robot.position()), 0.005) << "frame " << frame;
  }
  // One frame 25 cm away (a false detection, say): dropped, and the robot is back the next frame.
  const sim::Pose2 far{robot.x_m + 0.25, robot.y_m, robot.heading_rad};
  EXPECT_FALSE(tracker.Update(camera_.Render(far, {}), stamp_s).robot.has_value());
  stamp_s += kFrame_s;
  EXPECT_TRUE(tracker.Update(camera_.Render(robot, {}), stamp_s).robot.has_value());
  stamp_s += kFrame_s;
  // Carried there by hand: after confirm_jump_frames frames in a row the tracker follows.
  const cv::Mat carried = camera_.Render(far, {});
  for (int frame = 1; frame < tracker.options().robot_filter.confirm_jump_frames; ++frame, stamp_s += kFrame_s) {
    EXPECT_FALSE(tracker.Update(carried, stamp_s).robot.has_value());
  }
  const TrackedScene scene = tracker.Update(carried, stamp_s);
  ASSERT_TRUE(scene.robot.has_value());
  EXPECT_LT(sim::Distance(scene.robot->position(), far.position()), 0.002);
}

TEST_F(SceneTrackerTest, IgnoresWeakDetectionsAndKeepsTheRoomFrameWhenCornerTagsAreHidden) {
  SceneTracker tracker(layout_, intrinsics_, Options());
  AprilTagDetector detector({});
  const sim::Pose2 robot{0.1, 0.1, -0.5};
  std::vector<TagDetection> detections = detector.Detect(camera_.Render(robot, {{22, {0.0, -0.1, 0.0}}}));
  ASSERT_TRUE(tracker.UpdateFromDetections(detections, 0.0).robot.has_value());

  std::vector<TagDetection> weak = detections;
  for (TagDetection& d : weak) {
    if (d.id == layout_.robot.id) d.decision_margin = 5.0;
    if (d.id == 22) d.hamming = 2;
  }
  const TrackedScene weak_scene = tracker.UpdateFromDetections(weak, kFrame_s);
  EXPECT_FALSE(weak_scene.robot.has_value());
  ASSERT_EQ(weak_scene.cubes.count(22), 1u) << "a cube missed for one frame is still reported";

  std::vector<TagDetection> no_corners;
  for (const TagDetection& d : detections) {
    if (layout_.FindCorner(d.id) == nullptr) no_corners.push_back(d);
  }
  const TrackedScene hidden = tracker.UpdateFromDetections(no_corners, 2 * kFrame_s);
  EXPECT_TRUE(hidden.has_room_frame);
  EXPECT_EQ(hidden.room_frame_problem, "0 corner tags seen, at least 3 needed");
  ASSERT_TRUE(hidden.robot.has_value());
  EXPECT_LT(sim::Distance(hidden.robot->position(), robot.position()), 0.002);

  SceneTracker fresh(layout_, intrinsics_, Options());
  const TrackedScene blind = fresh.UpdateFromDetections(no_corners, 0.0);
  EXPECT_FALSE(blind.has_room_frame);
  EXPECT_FALSE(blind.robot.has_value());
  EXPECT_TRUE(blind.cubes.empty());
}

TEST_F(SceneTrackerTest, ACubeUnseenForNFramesIsDroppedAndComesBackWhereItReappears) {
  TrackerOptions options = Options();
  options.cube_missing_frames = 3;
  SceneTracker tracker(layout_, intrinsics_, options);
  const sim::Pose2 robot{-0.3, 0.0, 0.0};
  double stamp_s = 0;
  const cv::Mat with_cube = camera_.Render(robot, {{21, {0.2, 0.0, 0.0}}, {23, {0.0, 0.15, 0.0}}});
  const cv::Mat without = camera_.Render(robot, {{23, {0.0, 0.15, 0.0}}});
  for (int frame = 0; frame < 3; ++frame, stamp_s += kFrame_s) {
    EXPECT_EQ(tracker.Update(with_cube, stamp_s).cubes.size(), 2u);
  }
  for (int frame = 1; frame < options.cube_missing_frames; ++frame, stamp_s += kFrame_s) {
    EXPECT_EQ(tracker.Update(without, stamp_s).cubes.count(21), 1u) << "unseen for " << frame << " frames";
  }
  TrackedScene scene = tracker.Update(without, stamp_s);
  stamp_s += kFrame_s;
  EXPECT_EQ(scene.cubes.count(21), 0u);
  EXPECT_EQ(scene.cubes.count(23), 1u);
  // Put back somewhere else: a new track, reported at once where it is.
  scene = tracker.Update(camera_.Render(robot, {{21, {-0.1, -0.15, 1.0}}, {23, {0.0, 0.15, 0.0}}}), stamp_s);
  ASSERT_EQ(scene.cubes.count(21), 1u);
  EXPECT_LT(sim::Distance(scene.cubes.at(21).position(), {-0.1, -0.15}), 0.002);
}

TEST_F(SceneTrackerTest, ACubeInTheReceptacleIsDeliveredOnceUntilReset) {
  SceneTracker tracker(layout_, intrinsics_, Options());
  const sim::Pose2 robot{-0.3, 0.0, 0.0};
  const sim::Vec2 receptacle = testing_scene::Room().receptacle_center_m;
  const cv::Mat outside = camera_.Render(robot, {{26, {receptacle.x_m - 0.15, receptacle.y_m, 0.0}}});
  const cv::Mat inside = camera_.Render(robot, {{26, {receptacle.x_m, receptacle.y_m - 0.02, 0.0}}});
  double stamp_s = 0;
  std::vector<TrackedScene> scenes;
  for (int frame = 0; frame < 5; ++frame) scenes.push_back(tracker.Update(inside, stamp_s += kFrame_s));
  EXPECT_EQ(scenes[0].cubes.count(26), 1u) << "one frame inside is not yet a delivery";
  EXPECT_TRUE(scenes[0].newly_delivered_cubes.empty());
  EXPECT_EQ(scenes[1].newly_delivered_cubes, std::set<int>{26});
  EXPECT_EQ(scenes[1].cubes.count(26), 0u);
  int deliveries = 0;
  for (const TrackedScene& scene : scenes) deliveries += static_cast<int>(scene.newly_delivered_cubes.size());
  EXPECT_EQ(deliveries, 1);
  EXPECT_EQ(scenes[4].delivered_cubes, std::set<int>{26});
  // Taken out again by the person setting the table: still delivered, not back on the table.
  EXPECT_EQ(tracker.Update(outside, stamp_s += kFrame_s).cubes.count(26), 0u);
  tracker.Reset();
  const TrackedScene after_reset = tracker.Update(outside, stamp_s += kFrame_s);
  EXPECT_TRUE(after_reset.delivered_cubes.empty());
  EXPECT_EQ(after_reset.cubes.count(26), 1u);
}

TEST_F(SceneTrackerTest, RefusesAnImageOfTheWrongSizeAndStampsGoingBack) {
  SceneTracker tracker(layout_, intrinsics_, Options());
  EXPECT_THROW(tracker.Update(cv::Mat(480, 640, CV_8UC3, cv::Scalar(0)), 0.0), CameraError);
  tracker.UpdateFromDetections({}, 5.0);
  EXPECT_THROW(tracker.UpdateFromDetections({}, 4.0), CameraError);
  TrackerOptions bad = Options();
  bad.cube_filter.smoothing = 0;
  try {
    SceneTracker refused(layout_, intrinsics_, bad);
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_STREQ(error.what(), "tracker.cube_filter.smoothing must be in (0, 1], got 0");
  }
}

}  // namespace
}  // namespace sam::bridge
