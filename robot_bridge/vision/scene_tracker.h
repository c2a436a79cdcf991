// The tabletop, frame by frame: tags detected, the room frame fitted on the floor corner tags, the
// robot's and the cubes' poses height-corrected and filtered (jitter, impossible jumps, low
// confidence), cubes dropped after a few frames unseen and reported delivered once seen in the
// receptacle.
#pragma once

#include <opencv2/core.hpp>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "robot_bridge/vision/apriltag_detector.h"
#include "robot_bridge/vision/camera_intrinsics.h"
#include "robot_bridge/vision/corner_tag_average.h"
#include "robot_bridge/vision/lens_undistortion.h"
#include "robot_bridge/vision/pose_filter.h"
#include "robot_bridge/vision/room_frame.h"
#include "robot_bridge/vision/tag_layout.h"
#include "server/sim/geometry.h"

namespace sam::bridge {

// An axis-aligned floor rectangle (the receptacle), room metres.
struct ReceptacleRegion {
  sim::Vec2 center_m;
  double half_length_m = 0.0;  // along x
  double half_width_m = 0.0;   // along y
  bool Contains(sim::Vec2 p) const {
    return std::abs(p.x_m - center_m.x_m) <= half_length_m && std::abs(p.y_m - center_m.y_m) <= half_width_m;
  }
};

struct TrackerOptions {
  DetectorOptions detector;
  RoomFrameFitOptions room_frame;
  int corner_average_frames = 30;     // corner tags averaged over this many frames (1: none)
  double corner_restart_px = 2.0;     // a corner tag further from its average was moved: start again
  double min_decision_margin = 25.0;  // weaker detections are ignored
  int max_hamming = 1;                // detections with more corrected bits are ignored
  double max_size_error = 0.2;        // |measured / declared tag size - 1| above this: not a tag of the layout
  PoseFilterOptions robot_filter;
  PoseFilterOptions cube_filter{.max_speed_m_per_s = 1.0};
  int cube_missing_frames = 5;  // a cube unseen this many frames in a row is dropped
  std::optional<ReceptacleRegion> receptacle;
  int receptacle_frames = 2;  // seen inside this many frames in a row: delivered
};

struct TrackedScene {
  double stamp_s = 0.0;
  std::optional<sim::Pose2> robot;       // measured and accepted in this frame
  std::map<int, sim::Pose2> cubes;       // by tag id: on the table, seen within cube_missing_frames
  std::set<int> delivered_cubes;         // every cube seen in the receptacle since the last Reset
  std::set<int> newly_delivered_cubes;   // those delivered by this frame
  bool has_room_frame = false;           // fitted in this frame or kept from an earlier one
  std::string room_frame_problem;        // why this frame did not fit one (empty when it did)
  std::vector<TagDetection> detections;  // this frame's, in camera image pixels (distorted)
};

class SceneTracker {
 public:
  // Throws ConfigError for impossible options.
  SceneTracker(const TagLayout& layout, const CameraIntrinsics& intrinsics, const TrackerOptions& options = {});

  // Stamps must not decrease and the image must have the calibration's size: CameraError otherwise
  // (a camera's fault, not a config's).
  TrackedScene Update(const cv::Mat& bgr, double stamp_s);
  // The same from detections already made (camera image pixels).
  TrackedScene UpdateFromDetections(const std::vector<TagDetection>& detections, double stamp_s);

  // Forgets the cubes, the robot and the deliveries (a new episode); keeps the room frame.
  void Reset();

  const std::optional<RoomFrame>& room_frame() const { return room_frame_; }
  const LensUndistortion& undistortion() const { return undistortion_; }
  const TagLayout& layout() const { return layout_; }
  const TrackerOptions& options() const { return options_; }

 private:
  struct CubeTrack {
    PoseFilter filter;
    int missed_frames = 0;
    int inside_receptacle_frames = 0;
  };

  TagLayout layout_;
  TrackerOptions options_;
  LensUndistortion undistortion_;
  AprilTagDetector detector_;
  CornerTagAverage corner_average_;
  std::optional<RoomFrame> room_frame_;
  PoseFilter robot_filter_;
  std::map<int, CubeTrack> cubes_;
  std::set<int> delivered_;
  double last_stamp_s_ = -1e300;
};

}  // namespace sam::bridge
