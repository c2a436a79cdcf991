#include "robot_bridge/vision/corner_tag_average.h"

#include <algorithm>
#include <cassert>

namespace sam::bridge {

CornerTagAverage::CornerTagAverage(int window_frames, double restart_px)
    : window_frames_(window_frames), restart_px_(restart_px) {
  assert(window_frames >= 1 && restart_px > 0);
}

TagDetection CornerTagAverage::Add(const TagDetection& detection) {
  Mean& mean = means_[detection.id];
  bool moved = mean.count == 0;
  for (int k = 0; k < 4 && !moved; ++k) moved = cv::norm(detection.corners_px[k] - mean.corners_px[k]) > restart_px_;
  if (moved) mean.count = 0;
  mean.count = std::min(mean.count + 1, window_frames_);
  const double weight = 1.0 / mean.count;  // a running mean, then an exponential one over the window
  for (int k = 0; k < 4; ++k) mean.corners_px[k] += (detection.corners_px[k] - mean.corners_px[k]) * weight;
  TagDetection averaged = detection;
  averaged.corners_px = mean.corners_px;
  averaged.center_px = (mean.corners_px[0] + mean.corners_px[1] + mean.corners_px[2] + mean.corners_px[3]) * 0.25;
  return averaged;
}

}  // namespace sam::bridge
