// The optional `tracking` section of a station in the bridge config: the tracker's tuning.
//
//   tracking: {decimate: 2, blur_sigma_px: 0, threads: 1, min_decision_margin: 25, max_hamming: 1,
//              min_corner_tags: 3, cube_missing_frames: 5, receptacle_frames: 2, deadband_m: 0.0015,
//              deadband_deg: 0.75, smoothing: 0.6, max_robot_speed_m_per_s: 0.5,
//              max_cube_speed_m_per_s: 1.0, confirm_jump_frames: 3, corner_average_frames: 30}
//
// Every key is optional (the defaults above); the receptacle comes from the station's room.
#pragma once

#include <yaml-cpp/yaml.h>

#include "robot_bridge/vision/scene_tracker.h"

namespace sam::bridge {

// Throws ConfigError naming the key, the value and what is allowed.
TrackerOptions ParseTrackerOptions(const YAML::Node& tracking);

}  // namespace sam::bridge
