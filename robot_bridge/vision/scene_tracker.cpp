#include "robot_bridge/vision/scene_tracker.h"

#include <cmath>

#include "robot_bridge/config/config_error.h"
#include "robot_bridge/vision/vision_errors.h"
#include "server/sim/text_values.h"

namespace sam::bridge {
namespace {

TrackerOptions Checked(const TrackerOptions& options) {
  CheckPoseFilterOptions(options.robot_filter, "tracker.robot_filter");
  CheckPoseFilterOptions(options.cube_filter, "tracker.cube_filter");
  if (options.cube_missing_frames < 1) {
    throw ConfigError("tracker.cube_missing_frames must be >= 1, got " + std::to_string(options.cube_missing_frames));
  }
  if (options.receptacle_frames < 1) {
    throw ConfigError("tracker.receptacle_frames must be >= 1, got " + std::to_string(options.receptacle_frames));
  }
  if (options.room_frame.min_corner_tags < 2) {
    throw ConfigError("tracker.room_frame.min_corner_tags must be >= 2, got " +
                      std::to_string(options.room_frame.min_corner_tags));
  }
  if (options.corner_average_frames < 1) {
    throw ConfigError("tracker.corner_average_frames must be >= 1, got " +
                      std::to_string(options.corner_average_frames));
  }
  if (!(options.corner_restart_px > 0)) {
    throw ConfigError("tracker.corner_restart_px must be > 0, got " + sim::FormatDoubleText(options.corner_restart_px));
  }
  if (!(options.max_size_error > 0)) {
    throw ConfigError("tracker.max_size_error must be > 0, got " + sim::FormatDoubleText(options.max_size_error));
  }
  return options;
}

}  // namespace

SceneTracker::SceneTracker(const TagLayout& layout, const CameraIntrinsics& intrinsics, const TrackerOptions& options)
    : layout_(layout),
      options_(Checked(options)),
      undistortion_(intrinsics),
      detector_([&] {
        DetectorOptions detector = options.detector;
        detector.family = layout.family;
        return detector;
      }()),
      corner_average_(options_.corner_average_frames, options_.corner_restart_px),
      robot_filter_(options.robot_filter) {}

void SceneTracker::Reset() {
  robot_filter_ = PoseFilter(options_.robot_filter);
  cubes_.clear();
  delivered_.clear();
}

TrackedScene SceneTracker::Update(const cv::Mat& bgr, double stamp_s) {
  const cv::Size expected = undistortion_.intrinsics().image_size;
  if (bgr.size() != expected) {
    throw CameraError("camera image is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                      " but the calibration is for " + std::to_string(expected.width) + "x" +
                      std::to_string(expected.height));
  }
  return UpdateFromDetections(detector_.Detect(bgr), stamp_s);
}

TrackedScene SceneTracker::UpdateFromDetections(const std::vector<TagDetection>& detections, double stamp_s) {
  if (stamp_s < last_stamp_s_) {
    throw CameraError("SceneTracker::Update: stamp " + sim::FormatDoubleText(stamp_s) + " s is before the last, " +
                      sim::FormatDoubleText(last_stamp_s_) + " s");
  }
  last_stamp_s_ = stamp_s;
  TrackedScene scene;
  scene.stamp_s = stamp_s;
  scene.detections = detections;

  // Confident detections of the layout's tags, lens distortion removed; the best of repeated ids.
  std::map<int, TagDetection> usable;
  for (const TagDetection& detection : detections) {
    if (detection.decision_margin < options_.min_decision_margin || detection.hamming > options_.max_hamming) continue;
    const bool known =
        layout_.FindCorner(detection.id) != nullptr || detection.id == layout_.robot.id || layout_.IsCube(detection.id);
    if (!known) continue;
    auto [it, inserted] = usable.emplace(detection.id, detection);
    if (!inserted && detection.decision_margin > it->second.decision_margin) it->second = detection;
  }
  std::vector<cv::Point2d> corners;
  for (const auto& [id, detection] : usable)
    corners.insert(corners.end(), detection.corners_px.begin(), detection.corners_px.end());
  const std::vector<cv::Point2d> undistorted = undistortion_.UndistortPoints(corners);
  std::vector<TagDetection> ideal;
  std::size_t next = 0;
  for (const auto& [id, detection] : usable) {
    TagDetection copy = detection;
    for (cv::Point2d& corner : copy.corners_px) corner = undistorted[next++];
    copy.center_px = (copy.corners_px[0] + copy.corners_px[1] + copy.corners_px[2] + copy.corners_px[3]) * 0.25;
    ideal.push_back(layout_.FindCorner(id) != nullptr ? corner_average_.Add(copy) : copy);
  }

  std::string why_not;
  if (auto fitted =
          RoomFrame::Fit(ideal, layout_, undistortion_.intrinsics().camera_matrix, options_.room_frame, &why_not)) {
    room_frame_ = std::move(fitted);
  } else {
    scene.room_frame_problem = why_not;
  }
  scene.has_room_frame = room_frame_.has_value();

  std::set<int> seen_cubes;
  if (room_frame_) {
    auto measure = [&](const TagDetection& tag, double size_m, double height_m) -> std::optional<sim::Pose2> {
      const TagPlanePose measured = TagPoseOnPlane(*room_frame_, tag, size_m, height_m);
      if (std::abs(measured.size_ratio - 1.0) > options_.max_size_error) return std::nullopt;
      return measured.pose;
    };
    for (const TagDetection& tag : ideal) {
      if (tag.id == layout_.robot.id) {
        const auto tag_pose = measure(tag, layout_.robot.size_m, layout_.robot.height_m);
        if (tag_pose && robot_filter_.Update(RobotPoseFromTag(*tag_pose, layout_.robot), stamp_s)) {
          scene.robot = robot_filter_.pose();
        }
      } else if (layout_.IsCube(tag.id) && !delivered_.count(tag.id)) {
        const auto pose = measure(tag, layout_.cubes.size_m, layout_.cubes.height_m);
        if (!pose) continue;
        auto it = cubes_.try_emplace(tag.id, CubeTrack{PoseFilter(options_.cube_filter)}).first;
        if (it->second.filter.Update(*pose, stamp_s)) {
          seen_cubes.insert(tag.id);
          it->second.missed_frames = 0;
        }
      }
    }
  }

  for (auto it = cubes_.begin(); it != cubes_.end();) {
    CubeTrack& track = it->second;
    if (!seen_cubes.count(it->first)) ++track.missed_frames;
    const bool inside = seen_cubes.count(it->first) && options_.receptacle &&
                        options_.receptacle->Contains(track.filter.pose().position());
    track.inside_receptacle_frames = inside ? track.inside_receptacle_frames + 1 : 0;
    if (track.inside_receptacle_frames >= options_.receptacle_frames) {
      delivered_.insert(it->first);
      scene.newly_delivered_cubes.insert(it->first);
      it = cubes_.erase(it);
    } else if (track.missed_frames >= options_.cube_missing_frames || !track.filter.has_pose()) {
      it = cubes_.erase(it);
    } else {
      scene.cubes.emplace(it->first, track.filter.pose());
      ++it;
    }
  }
  scene.delivered_cubes = delivered_;
  return scene;
}

}  // namespace sam::bridge
