// A station's Reset/Step against its mirror, from what its camera sees (docs/ROBOT.md, "How one step runs"):
//  * Reset waits (on the station's clock) until the room frame, the robot and at least one cube
//    are tracked and the robot can be driven (a Vector picked up gives control back once it is
//    put down; the driver then reports no fault), then starts the mirror's episode from that table
//    (sim::Environment::ResetToScene), so the observation is built as in training. The client's seed is ignored: a
//    person sets the table. Not seen within timing.reset_timeout_s: sim::EpisodeStateError saying what is missing.
//  * Step plans the action in the mirror, drives the robot along the plan's waypoints with the
//    waypoint controller from tracked poses (one control tick per camera frame), stops the wheels,
//    waits until the table is still, writes the tracked poses into the mirror (its maps take a view
//    every 25 cm of the way, as the simulator's do) and scores the step as sim::Environment::Step
//    does (delivered cubes, partial rewards over the step's start, collision and non-movement
//    penalties, the inactivity cutoff).
//  * Safety: the wheels stop before the robot's newest pose is older than timing.pose_timeout_s
//    (at the last frame before it would be; until fresh poses come back, within the action's
//    timeout), and on StopRobot (CloseEnv, client gone, SIGINT/SIGTERM: the station pool calls it
//    and raises the call's StopSignal); each stop is logged with its cause by the robot driver.
// StepInfo.physics_steps counts the step's control ticks (camera frames while driving and while
// waiting for stillness); distance_m is the distance driven by the tracked robot.
#pragma once

#include <opencv2/core.hpp>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "robot_bridge/bridge/clock.h"
#include "robot_bridge/bridge/station.h"
#include "robot_bridge/config/bridge_config.h"
#include "robot_bridge/control/waypoint_controller.h"
#include "robot_bridge/stations/station_hardware.h"
#include "robot_bridge/vision/scene_tracker.h"
#include "robot_bridge/vision/tag_layout.h"
#include "server/sim/config.h"

namespace sam::bridge {

struct TrackedStationParts {
  std::string name;
  sim::EnvConfig room;                   // the station's room preset: its size
  std::vector<sim::Obstacle> obstacles;  // the room's static obstacles the mirror is given
  StationTiming timing;
  TagLayout layout;
  CameraIntrinsics intrinsics;
  TrackerOptions tracking;  // its receptacle is set from the room when unset
  std::unique_ptr<StationHardware> hardware;
  // The station's own clock, used instead of the one the constructor is given when set: each fake
  // world keeps its own simulated time, so stations advancing theirs do not age each other's poses.
  std::unique_ptr<Clock> own_clock;
  WaypointControllerOptions control;  // its timeout and pose timeout are taken from `timing`
  // The camera's frame interval. Poses are checked once a frame, so the wheels stop at the first
  // frame whose pose would be older than timing.pose_timeout_s by the next one.
  double frame_period_s = 1.0 / 30;
  // The longest wait for a still table after the drive; the step goes on (logged) after it.
  double max_still_wait_s = 10.0;
  // Reset takes the table once it has been seen set in this many frames in a row.
  int reset_confirm_frames = 3;
};

class TrackedStation final : public Station {
 public:
  // Throws ConfigError for impossible tracking options.
  TrackedStation(TrackedStationParts parts, Clock& clock);
  ~TrackedStation() override;

  void StopRobot(const std::string& cause) override;
  const sim::Observation& Reset(sim::Environment& mirror, const StopSignal& stop) override;
  const sim::StepResult& Step(sim::Environment& mirror, int action, const StopSignal& stop) override;
  std::string CameraViewPng() const override;

  const std::string& name() const { return name_; }
  StationHardware& hardware() { return *hardware_; }
  // The newest tracked robot pose and its stamp (for tests and the view).
  std::optional<sim::Pose2> robot_pose() const { return robot_pose_; }
  const std::map<int, int>& cube_index_by_tag() const { return cube_index_by_tag_; }

 private:
  // Reads a frame and tracks it; remembers the newest robot pose and every cube's last pose.
  const TrackedScene& TrackNextFrame();
  // Throws sim::StepAbandonedError (the episode ends) when a stop came since `stops_before`.
  void ThrowIfStopped(const StopSignal& stop, std::uint64_t stops_before, const char* call);
  std::string WhatIsMissing(const TrackedScene& scene) const;
  ControlOutcome Drive(const sim::ActionPlan& plan, const StopSignal& stop, std::uint64_t stops_before, int& ticks);
  void WaitUntilStill(const StopSignal& stop, std::uint64_t stops_before, int& ticks);
  void StopWheels();

  const std::string name_;
  const sim::EnvConfig room_;
  const std::vector<sim::Obstacle> obstacles_;
  const StationTiming timing_;
  const double max_still_wait_s_;
  const int reset_confirm_frames_;
  std::unique_ptr<Clock> own_clock_;
  Clock& clock_;
  std::unique_ptr<StationHardware> hardware_;
  SceneTracker tracker_;
  WaypointController controller_;

  // Stops by StopRobot, counted, so a call sees one that landed before its stop signal was raised.
  std::atomic<std::uint64_t> stop_count_{0};
  mutable std::mutex stop_cause_mutex_;
  std::string last_stop_cause_;  // guarded by stop_cause_mutex_

  // Episode state, on the instance's worker only.
  TrackedScene scene_;  // of the newest frame
  cv::Mat frame_bgr_;   // the newest frame
  std::optional<sim::Pose2> robot_pose_;
  double robot_stamp_s_ = 0.0;
  std::map<int, sim::Pose2> last_cube_poses_;    // by tag id, the last pose each was tracked at
  std::vector<sim::Pose2> views_along_the_way_;  // robot poses the step's maps add a view from
  std::map<int, int> cube_index_by_tag_;         // tag id -> mirror cube index
  std::set<int> counted_deliveries_;             // tag ids already rewarded this episode
  bool episode_active_ = false;
  sim::StepResult last_result_;  // what Step returns; its info is the previous step's at the next
  int inactivity_ = 0;
};

}  // namespace sam::bridge
