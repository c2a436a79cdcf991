#include "robot_bridge/vision/room_frame.h"

#include <opencv2/calib3d.hpp>

#include <cmath>
#include <sstream>

namespace sam::bridge {
namespace {

cv::Point2d Apply(const cv::Matx33d& h, double x, double y) {
  const cv::Vec3d p = h * cv::Vec3d(x, y, 1.0);
  return {p[0] / p[2], p[1] / p[2]};
}

}  // namespace

std::array<sim::Vec2, 4> TagCornersInTagFrame(double size_m) {
  const double h = size_m / 2;
  return {sim::Vec2{-h, -h}, sim::Vec2{h, -h}, sim::Vec2{h, h}, sim::Vec2{-h, h}};
}

std::array<sim::Vec2, 4> CornerTagRoomCorners(const CornerTag& tag) {
  std::array<sim::Vec2, 4> corners = TagCornersInTagFrame(tag.size_m);
  const double c = std::cos(tag.rotation_rad), s = std::sin(tag.rotation_rad);
  for (sim::Vec2& p : corners) {
    p = {tag.center_m.x_m + c * p.x_m - s * p.y_m, tag.center_m.y_m + s * p.x_m + c * p.y_m};
  }
  return corners;
}

std::optional<RoomFrame> RoomFrame::Fit(const std::vector<TagDetection>& undistorted, const TagLayout& layout,
                                        const cv::Matx33d& camera_matrix, const RoomFrameFitOptions& options,
                                        std::string* why_not) {
  auto refuse = [&](const std::string& reason) -> std::optional<RoomFrame> {
    if (why_not) *why_not = reason;
    return std::nullopt;
  };
  std::vector<cv::Point2d> room_points, image_points;
  RoomFrame frame;
  for (const TagDetection& detection : undistorted) {
    const CornerTag* tag = layout.FindCorner(detection.id);
    if (tag == nullptr) continue;
    if (std::find(frame.corner_tags_used_.begin(), frame.corner_tags_used_.end(), tag->id) !=
        frame.corner_tags_used_.end()) {
      return refuse("corner tag " + std::to_string(tag->id) + " is seen twice");
    }
    frame.corner_tags_used_.push_back(tag->id);
    const auto room_corners = CornerTagRoomCorners(*tag);
    for (int k = 0; k < 4; ++k) {
      room_points.emplace_back(room_corners[k].x_m, room_corners[k].y_m);
      image_points.push_back(detection.corners_px[k]);
    }
  }
  const int seen = static_cast<int>(frame.corner_tags_used_.size());
  if (seen < std::max(1, options.min_corner_tags)) {
    return refuse(std::to_string(seen) + " corner tags seen, at least " + std::to_string(options.min_corner_tags) +
                  " needed");
  }
  const cv::Mat homography = cv::findHomography(room_points, image_points, 0);
  if (homography.empty()) return refuse("the corner tags do not determine a floor homography");
  frame.room_to_image_ = cv::Matx33d(homography);
  frame.image_to_room_ = frame.room_to_image_.inv();
  frame.camera_matrix_ = camera_matrix;

  double squared_sum = 0.0;
  for (std::size_t i = 0; i < room_points.size(); ++i) {
    const cv::Point2d d = Apply(frame.room_to_image_, room_points[i].x, room_points[i].y) - image_points[i];
    squared_sum += d.dot(d);
  }
  frame.rms_reprojection_px_ = std::sqrt(squared_sum / static_cast<double>(room_points.size()));
  if (frame.rms_reprojection_px_ > options.max_rms_reprojection_px) {
    std::ostringstream reason;
    reason << "the floor homography misses the corner tags by " << frame.rms_reprojection_px_ << " px RMS (at most "
           << options.max_rms_reprojection_px << " allowed): a corner tag moved or its position is mismeasured";
    return refuse(reason.str());
  }

  // H ~ K [r1 r2 t] for floor points (x, y, 0): the camera pose up to scale and sign.
  const cv::Matx33d b = camera_matrix.inv() * frame.room_to_image_;
  const cv::Vec3d b1(b(0, 0), b(1, 0), b(2, 0)), b2(b(0, 1), b(1, 1), b(2, 1)), b3(b(0, 2), b(1, 2), b(2, 2));
  double scale = 2.0 / (cv::norm(b1) + cv::norm(b2));
  if (b3[2] * scale < 0) scale = -scale;  // the floor lies in front of the camera
  const cv::Vec3d r1 = b1 * scale, r2 = b2 * scale, r3 = r1.cross(r2);
  cv::Matx33d rotation(r1[0], r2[0], r3[0], r1[1], r2[1], r3[1], r1[2], r2[2], r3[2]);
  cv::SVD svd(cv::Mat(rotation), cv::SVD::FULL_UV);
  rotation = cv::Matx33d(cv::Mat(svd.u * svd.vt));
  cv::Vec3d rvec;
  cv::Rodrigues(rotation, rvec);
  cv::Vec3d tvec = b3 * scale;
  std::vector<cv::Point3d> floor_points;
  for (const cv::Point2d& p : room_points) floor_points.emplace_back(p.x, p.y, 0.0);
  cv::solvePnPRefineLM(floor_points, image_points, cv::Mat(camera_matrix), cv::noArray(), rvec, tvec);
  cv::Mat refined;
  cv::Rodrigues(rvec, refined);
  frame.rotation_ = cv::Matx33d(refined);
  frame.translation_m_ = tvec;
  const cv::Vec3d center = -(frame.rotation_.t() * tvec);
  frame.camera_position_m_ = {center[0], center[1], center[2]};
  if (!(center[2] > 0)) return refuse("the recovered camera is not above the floor");
  return frame;
}

cv::Point2d RoomFrame::ImageFromFloor(sim::Vec2 floor_m) const {
  return Apply(room_to_image_, floor_m.x_m, floor_m.y_m);
}

sim::Vec2 RoomFrame::FloorFromImage(cv::Point2d undistorted_px) const {
  const cv::Point2d p = Apply(image_to_room_, undistorted_px.x, undistorted_px.y);
  return {p.x, p.y};
}

sim::Vec2 RoomFrame::PlaneFromImage(cv::Point2d undistorted_px, double height_m) const {
  // The floor point of the ray comes from the homography (exact on the floor even with a slightly
  // wrong camera matrix); the camera centre only scales it towards the camera's foot.
  const sim::Vec2 floor = FloorFromImage(undistorted_px);
  const double keep = (camera_position_m_.z - height_m) / camera_position_m_.z;
  return {camera_position_m_.x + (floor.x_m - camera_position_m_.x) * keep,
          camera_position_m_.y + (floor.y_m - camera_position_m_.y) * keep};
}

cv::Point2d RoomFrame::ImageFromRoom(cv::Point3d room_m) const {
  const cv::Vec3d camera = rotation_ * cv::Vec3d(room_m.x, room_m.y, room_m.z) + translation_m_;
  const cv::Vec3d pixel = camera_matrix_ * camera;
  return {pixel[0] / pixel[2], pixel[1] / pixel[2]};
}

TagPlanePose TagPoseOnPlane(const RoomFrame& frame, const TagDetection& undistorted, double size_m, double height_m) {
  const std::array<sim::Vec2, 4> local = TagCornersInTagFrame(size_m);
  std::array<sim::Vec2, 4> room;
  sim::Vec2 centroid;
  for (int k = 0; k < 4; ++k) {
    room[k] = frame.PlaneFromImage(undistorted.corners_px[k], height_m);
    centroid.x_m += room[k].x_m / 4;
    centroid.y_m += room[k].y_m / 4;
  }
  // Rigid 2-D fit (the local corners are centred): the rotation that best maps local onto room.
  double dot = 0.0, cross = 0.0, room_spread = 0.0, local_spread = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double rx = room[k].x_m - centroid.x_m, ry = room[k].y_m - centroid.y_m;
    dot += local[k].x_m * rx + local[k].y_m * ry;
    cross += local[k].x_m * ry - local[k].y_m * rx;
    room_spread += rx * rx + ry * ry;
    local_spread += local[k].x_m * local[k].x_m + local[k].y_m * local[k].y_m;
  }
  TagPlanePose result;
  const double heading = std::atan2(cross, dot);
  result.pose = {centroid.x_m, centroid.y_m, sim::WrapHeading(heading)};
  result.size_ratio = std::sqrt(room_spread / local_spread);
  const double c = std::cos(heading), s = std::sin(heading);
  double residual = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double ex = centroid.x_m + c * local[k].x_m - s * local[k].y_m - room[k].x_m;
    const double ey = centroid.y_m + s * local[k].x_m + c * local[k].y_m - room[k].y_m;
    residual += ex * ex + ey * ey;
  }
  result.fit_residual_m = std::sqrt(residual / 4);
  return result;
}

sim::Pose2 RobotPoseFromTag(const sim::Pose2& tag_pose, const RobotTag& robot_tag) {
  const double heading = sim::WrapHeading(tag_pose.heading_rad - robot_tag.rotation_rad);
  const double c = std::cos(heading), s = std::sin(heading);
  return {tag_pose.x_m - (c * robot_tag.offset_m.x_m - s * robot_tag.offset_m.y_m),
          tag_pose.y_m - (s * robot_tag.offset_m.x_m + c * robot_tag.offset_m.y_m), heading};
}

sim::Pose2 TagPoseOnRobot(const sim::Pose2& robot_pose, const RobotTag& robot_tag) {
  const double c = std::cos(robot_pose.heading_rad), s = std::sin(robot_pose.heading_rad);
  return {robot_pose.x_m + c * robot_tag.offset_m.x_m - s * robot_tag.offset_m.y_m,
          robot_pose.y_m + s * robot_tag.offset_m.x_m + c * robot_tag.offset_m.y_m,
          sim::WrapHeading(robot_pose.heading_rad + robot_tag.rotation_rad)};
}

}  // namespace sam::bridge
