#include "robot_bridge/vision/camera_pose.h"

#include <cassert>

namespace sam::bridge {

CameraPose LookAt(const cv::Point3d& eye_m, const cv::Point3d& target_m, const cv::Vec3d& image_up) {
  const cv::Vec3d eye(eye_m.x, eye_m.y, eye_m.z);
  const cv::Vec3d forward = cv::normalize(cv::Vec3d(target_m.x, target_m.y, target_m.z) - eye);
  const cv::Vec3d down_raw = -(image_up - forward * forward.dot(image_up));
  assert(cv::norm(down_raw) > 1e-9);
  const cv::Vec3d down = cv::normalize(down_raw);
  const cv::Vec3d right = down.cross(forward);
  CameraPose pose;
  pose.rotation =
      cv::Matx33d(right[0], right[1], right[2], down[0], down[1], down[2], forward[0], forward[1], forward[2]);
  pose.translation_m = -(pose.rotation * eye);
  return pose;
}

}  // namespace sam::bridge
