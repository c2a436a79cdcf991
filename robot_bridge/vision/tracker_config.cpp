#include "robot_bridge/vision/tracker_config.h"

#include "robot_bridge/config/config_error.h"
#include "robot_bridge/config/yaml_fields.h"
#include "robot_bridge/vision/apriltag_detector.h"

namespace sam::bridge {

TrackerOptions ParseTrackerOptions(const YAML::Node& tracking) {
  TrackerOptions options;
  if (!tracking || tracking.IsNull()) return options;
  const YamlFields fields(tracking, "tracking");
  fields.RejectUnknownKeys({"decimate", "blur_sigma_px", "threads", "min_decision_margin", "max_hamming",
                            "min_corner_tags", "cube_missing_frames", "receptacle_frames", "deadband_m", "deadband_deg",
                            "smoothing", "max_robot_speed_m_per_s", "max_cube_speed_m_per_s", "confirm_jump_frames",
                            "corner_average_frames"});
  auto integer = [&](const char* key, int fallback) { return fields.OptionalInt(key).value_or(fallback); };
  options.detector.decimate = fields.OptionalDouble("decimate", options.detector.decimate);
  options.detector.blur_sigma_px = fields.OptionalDouble("blur_sigma_px", options.detector.blur_sigma_px);
  options.detector.threads = integer("threads", options.detector.threads);
  options.min_decision_margin = fields.OptionalDouble("min_decision_margin", options.min_decision_margin);
  options.max_hamming = fields.OptionalIntIn("max_hamming", 0, 3).value_or(options.max_hamming);
  options.detector.max_hamming_bits = std::max(options.detector.max_hamming_bits, options.max_hamming);
  options.room_frame.min_corner_tags = integer("min_corner_tags", options.room_frame.min_corner_tags);
  options.cube_missing_frames = integer("cube_missing_frames", options.cube_missing_frames);
  options.corner_average_frames = integer("corner_average_frames", options.corner_average_frames);
  if (options.corner_average_frames < 1) {
    fields.Fail("corner_average_frames", "must be >= 1, got " + std::to_string(options.corner_average_frames));
  }
  options.receptacle_frames = integer("receptacle_frames", options.receptacle_frames);
  for (PoseFilterOptions* filter : {&options.robot_filter, &options.cube_filter}) {
    filter->deadband_m = fields.OptionalDouble("deadband_m", filter->deadband_m);
    filter->deadband_rad =
        sim::DegreesToRadians(fields.OptionalDouble("deadband_deg", filter->deadband_rad * 180 / 3.14159265358979));
    filter->smoothing = fields.OptionalDouble("smoothing", filter->smoothing);
    filter->confirm_jump_frames = integer("confirm_jump_frames", filter->confirm_jump_frames);
  }
  options.robot_filter.max_speed_m_per_s =
      fields.OptionalDouble("max_robot_speed_m_per_s", options.robot_filter.max_speed_m_per_s);
  options.cube_filter.max_speed_m_per_s =
      fields.OptionalDouble("max_cube_speed_m_per_s", options.cube_filter.max_speed_m_per_s);
  // The tracker and the detector check the ranges and name what is allowed.
  CheckPoseFilterOptions(options.robot_filter, "tracking");
  CheckPoseFilterOptions(options.cube_filter, "tracking");
  AprilTagDetector check(options.detector);
  return options;
}

}  // namespace sam::bridge
