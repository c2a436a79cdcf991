// A picture of what the tracker sees, drawn over the camera image: every detection (outline,
// corner 0 marked, id), the room frame (a 10 cm floor grid and the receptacle), the tracked robot
// (its outline and heading at its tag's height) and the tracked cubes, and a status line.
#pragma once

#include <opencv2/core.hpp>

#include <optional>

#include "robot_bridge/vision/scene_tracker.h"

namespace sam::bridge {

struct TrackingViewStyle {
  double grid_step_m = 0.1;
  double room_length_m = 1.0;  // the grid covers [-length/2, length/2] x [-width/2, width/2]
  double room_width_m = 0.5;
  double robot_length_m = 0.10;
  double robot_width_m = 0.065;
  double cube_side_m = 0.044;
};

cv::Mat DrawTrackingView(const cv::Mat& camera_bgr, const TrackedScene& scene, const SceneTracker& tracker,
                         const TrackingViewStyle& style = {});

}  // namespace sam::bridge
