// The floor corner tags do not move and neither does the camera: averaging each corner tag's
// corners over recent frames takes the sensor noise out of the room frame. A corner that lands
// far from its average means the camera or the tag was moved: that tag's average starts again.
#pragma once

#include <array>
#include <map>

#include "robot_bridge/vision/apriltag_detector.h"

namespace sam::bridge {

class CornerTagAverage {
 public:
  // `window_frames` >= 1 (1: no averaging); `restart_px` > 0.
  CornerTagAverage(int window_frames, double restart_px);

  // Folds in this frame's detection (undistorted pixels) of a corner tag; returns the average.
  TagDetection Add(const TagDetection& detection);
  void Clear() { means_.clear(); }

 private:
  struct Mean {
    std::array<cv::Point2d, 4> corners_px;
    int count = 0;
  };
  int window_frames_;
  double restart_px_;
  std::map<int, Mean> means_;
};

}  // namespace sam::bridge
