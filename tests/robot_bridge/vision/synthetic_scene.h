// The tabletop the vision tests look at: a SmallEmpty-sized room (1 x 0.5 m), its tag layout and a
// wide, distorted 1280x720 camera about a metre above it.
#pragma once

#include <yaml-cpp/yaml.h>

#include "robot_bridge/fake_world/synthetic_tabletop_camera.h"
#include "robot_bridge/vision/camera_intrinsics.h"
#include "robot_bridge/vision/camera_pose.h"
#include "robot_bridge/vision/tag_layout.h"

namespace sam::bridge::testing_scene {

// The tag layout of the test table, as a tag layout file holds it.
inline constexpr const char* kLayoutYaml = R"(
corners:
  - {id: 0, size_m: 0.06, x_m: -0.46, y_m: -0.21}
  - {id: 1, size_m: 0.06, x_m: 0.46, y_m: -0.21, rotation_deg: 90}
  - {id: 2, size_m: 0.06, x_m: 0.32, y_m: 0.21, rotation_deg: 180}
  - {id: 3, size_m: 0.06, x_m: -0.46, y_m: 0.21, rotation_deg: -90}
robot: {id: 10, size_m: 0.04, height_m: 0.07, offset_x_m: -0.01, offset_y_m: 0.0, rotation_deg: 90}
cubes: {id_range: [20, 29], size_m: 0.032, height_m: 0.044}
)";

inline TagLayout Layout() { return ParseTagLayout(YAML::Load(kLayoutYaml), "test tags"); }

inline CameraIntrinsics Intrinsics() {
  CameraIntrinsics intrinsics = CameraIntrinsics::Pinhole(1000.0, {1280, 720});
  intrinsics.camera_matrix(0, 2) = 645.0;
  intrinsics.camera_matrix(1, 2) = 352.0;
  intrinsics.camera_matrix(1, 1) = 1002.0;
  intrinsics.distortion_coefficients = (cv::Mat_<double>(1, 5) << -0.28, 0.09, 0.0008, -0.0005, -0.012);
  return intrinsics;
}

// Slightly off-centre and tilted, as a camera clamped over a real table would be.
inline CameraPose Pose() { return LookAt({0.03, -0.06, 0.95}, {0.0, 0.0, 0.0}, {0.05, 1.0, 0.0}); }

inline TabletopRoom Room() { return TabletopRoom{}; }

}  // namespace sam::bridge::testing_scene
