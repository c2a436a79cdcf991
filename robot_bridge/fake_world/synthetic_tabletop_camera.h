// A camera over a tabletop room that does not exist: it renders what a real overhead camera would
// see (floor, walls, the tinted receptacle, tag36h11 patterns made with apriltag_to_image on the
// floor corners, on the robot's top and on the cubes' tops at their heights), perspective-correct,
// then lens distortion, blur and sensor noise from a seed. For tests and the fake world.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <map>
#include <optional>

#include "robot_bridge/fake_world/distorted_camera_renderer.h"
#include "robot_bridge/vision/camera_intrinsics.h"
#include "robot_bridge/vision/camera_pose.h"
#include "robot_bridge/vision/tag_family.h"
#include "robot_bridge/vision/tag_layout.h"
#include "server/sim/geometry.h"

namespace sam::bridge {

struct TabletopRoom {
  double length_m = 1.0;  // along x, centred on the origin
  double width_m = 0.5;   // along y
  sim::Vec2 receptacle_center_m{0.425, 0.175};
  double receptacle_width_m = 0.15;
  double wall_height_m = 0.10;
  double wall_thickness_m = 0.03;
};

struct SyntheticCameraOptions {
  double blur_sigma_px = 0.6;
  double noise_std = 2.0;  // grey levels
  std::uint64_t seed = 1;
  int supersample = 2;
  double robot_length_m = 0.10;  // body box, centred on the robot's origin
  double robot_width_m = 0.065;
  double cube_side_m = 0.044;  // cube footprint; the height is the layout's cubes.height_m
};

class SyntheticTabletopCamera {
 public:
  SyntheticTabletopCamera(const CameraIntrinsics& intrinsics, const CameraPose& pose, const TabletopRoom& room,
                          const TagLayout& layout, const SyntheticCameraOptions& options = {});

  // A BGR image of the intrinsics' size. Cube ids must be the layout's (asserted). Each call
  // draws fresh noise from the seeded generator, so a sequence of calls is reproducible.
  cv::Mat Render(const std::optional<sim::Pose2>& robot, const std::map<int, sim::Pose2>& cubes);

  // Where a room point (z up) appears in the distorted image: the truth for tests.
  cv::Point2d ProjectToImage(const cv::Point3d& room_m) const { return renderer_.ProjectToImage(room_m); }
  const CameraIntrinsics& intrinsics() const { return renderer_.intrinsics(); }
  const CameraPose& pose() const { return pose_; }

 private:
  void DrawTag(int id, double size_m, const sim::Pose2& pose, double height_m);
  void DrawBox(const sim::Pose2& pose, double length_m, double width_m, double height_m, const cv::Scalar& side_bgr,
               const cv::Scalar& top_bgr);

  CameraPose pose_;
  TabletopRoom room_;
  TagLayout layout_;
  SyntheticCameraOptions options_;
  TagFamily family_;
  std::map<int, cv::Mat> tag_images_;
  DistortedCameraRenderer renderer_;
  cv::RNG rng_;
};

}  // namespace sam::bridge
