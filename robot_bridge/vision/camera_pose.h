// Where a camera is: the rigid transform from room coordinates (metres, z up from the floor) to
// camera coordinates (x right in the image, y down, z along the optical axis).
#pragma once

#include <opencv2/core.hpp>

namespace sam::bridge {

struct CameraPose {
  cv::Matx33d rotation = cv::Matx33d::eye();  // room -> camera
  cv::Vec3d translation_m;                    // room -> camera

  cv::Vec3d ToCamera(const cv::Point3d& room_m) const {
    return rotation * cv::Vec3d(room_m.x, room_m.y, room_m.z) + translation_m;
  }
};

// A camera at `eye_m` looking at `target_m`, with `image_up` (a room direction, not along the
// view) pointing up in the image. Asserts the view and up directions are not parallel.
CameraPose LookAt(const cv::Point3d& eye_m, const cv::Point3d& target_m, const cv::Vec3d& image_up = {0, 1, 0});

}  // namespace sam::bridge
