// The room frame seen by a fixed camera, fitted on the floor corner tags at their known room
// positions: a floor homography (room floor <-> undistorted image) over every corner of every
// corner tag seen, and the camera pose recovered from it and the intrinsics. Never a per-tag 3-D
// pose (that flips for tags nearly parallel to the image). Points at a height above the floor
// (tags on the robot and on the cubes) come from the pixel's ray cut with the plane z = height_m.
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

#include "robot_bridge/vision/apriltag_detector.h"
#include "robot_bridge/vision/tag_layout.h"
#include "server/sim/geometry.h"

namespace sam::bridge {

// A tag's corners in its own frame (x along its printed left-to-right axis, y to its printed top,
// origin at its centre), in the detector's corner order.
std::array<sim::Vec2, 4> TagCornersInTagFrame(double size_m);

// The room positions of a floor corner tag's corners, in the detector's corner order.
std::array<sim::Vec2, 4> CornerTagRoomCorners(const CornerTag& tag);

struct RoomFrameFitOptions {
  int min_corner_tags = 3;               // seen this frame
  double max_rms_reprojection_px = 3.0;  // a worse fit means a tag moved or a position is mismeasured
};

class RoomFrame {
 public:
  // `undistorted` are detections whose corners have had lens distortion removed. Returns nullopt
  // (and why in `why_not`) when too few corner tags are seen or the fit is poor.
  static std::optional<RoomFrame> Fit(const std::vector<TagDetection>& undistorted, const TagLayout& layout,
                                      const cv::Matx33d& camera_matrix, const RoomFrameFitOptions& options,
                                      std::string* why_not = nullptr);

  // Room floor (x_m, y_m) -> undistorted pixel, and back.
  cv::Point2d ImageFromFloor(sim::Vec2 floor_m) const;
  sim::Vec2 FloorFromImage(cv::Point2d undistorted_px) const;
  // Where the pixel's ray meets the plane z = height_m (height_m below the camera).
  sim::Vec2 PlaneFromImage(cv::Point2d undistorted_px, double height_m) const;
  // A room point (z up from the floor) -> undistorted pixel, through the recovered camera pose.
  cv::Point2d ImageFromRoom(cv::Point3d room_m) const;

  const cv::Matx33d& floor_homography() const { return room_to_image_; }
  cv::Point3d camera_position_m() const { return camera_position_m_; }
  double rms_reprojection_px() const { return rms_reprojection_px_; }
  const std::vector<int>& corner_tags_used() const { return corner_tags_used_; }

 private:
  cv::Matx33d room_to_image_;
  cv::Matx33d image_to_room_;
  cv::Matx33d camera_matrix_;
  cv::Matx33d rotation_;     // room -> camera
  cv::Vec3d translation_m_;  // room -> camera
  cv::Point3d camera_position_m_;
  double rms_reprojection_px_ = 0.0;
  std::vector<int> corner_tags_used_;
};

struct TagPlanePose {
  sim::Pose2 pose;              // centre; heading of the tag's printed left-to-right axis
  double size_ratio = 1.0;      // measured / declared size: far from 1 means a wrong height or a bad detection
  double fit_residual_m = 0.0;  // RMS distance of the corners from the rigid fit
};

// The pose of a tag lying flat at height_m, by a rigid fit of its four corners cut with that plane.
TagPlanePose TagPoseOnPlane(const RoomFrame& frame, const TagDetection& undistorted, double size_m, double height_m);

// The robot's pose from its tag's pose and the layout's offset and rotation.
sim::Pose2 RobotPoseFromTag(const sim::Pose2& tag_pose, const RobotTag& robot_tag);
// The tag's pose on a robot at `robot_pose` (the inverse, for rendering and tests).
sim::Pose2 TagPoseOnRobot(const sim::Pose2& robot_pose, const RobotTag& robot_tag);

}  // namespace sam::bridge
