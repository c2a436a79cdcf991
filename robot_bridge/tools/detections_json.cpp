#include "robot_bridge/tools/detections_json.h"

namespace sam::bridge {

nlohmann::ordered_json DetectionsJson(const std::vector<TagDetection>& detections) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const TagDetection& detection : detections) {
    nlohmann::ordered_json corners = nlohmann::ordered_json::array();
    for (const cv::Point2d& corner : detection.corners_px) corners.push_back({corner.x, corner.y});
    nlohmann::ordered_json entry;
    entry["id"] = detection.id;
    entry["corners"] = corners;
    entry["center"] = {detection.center_px.x, detection.center_px.y};
    entry["hamming"] = detection.hamming;
    entry["decision_margin"] = detection.decision_margin;
    list.push_back(entry);
  }
  nlohmann::ordered_json result;
  result["detections"] = list;
  return result;
}

}  // namespace sam::bridge
