// The JSON `sam_bridge_tool detect` prints: {"detections": [{"id", "corners": [[x, y] x 4],
// "center": [x, y], "hamming", "decision_margin"}]}, corners in image pixels in the detector's order.
#pragma once

#include <nlohmann/json.hpp>

#include <vector>

#include "robot_bridge/vision/apriltag_detector.h"

namespace sam::bridge {

// Keys in the documented order.
nlohmann::ordered_json DetectionsJson(const std::vector<TagDetection>& detections);

}  // namespace sam::bridge
