#include "robot_bridge/stations/tracked_station.h"

#include <spdlog/spdlog.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "robot_bridge/stations/mirror_table.h"
#include "robot_bridge/stations/stillness_watch.h"
#include "robot_bridge/vision/tracking_view.h"
#include "robot_bridge/vision/vision_errors.h"
#include "server/sim/constants.h"
#include "server/sim/environment.h"
#include "server/sim/rewards.h"
#include "server/sim/step_bookkeeping.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

namespace {

TrackerOptions WithReceptacle(TrackerOptions options, const sim::EnvConfig& room) {
  if (!options.receptacle) {
    options.receptacle = ReceptacleRegion{sim::ReceptacleCenter(room.room_length, room.room_width),
                                          sim::kReceptacleWidth_m / 2, sim::kReceptacleWidth_m / 2};
  }
  return options;
}

WaypointControllerOptions WithTiming(WaypointControllerOptions options, const StationTiming& timing,
                                     double frame_period_s) {
  options.timeout_s = timing.action_timeout_s;
  options.pose_timeout_s = std::max(timing.pose_timeout_s / 2, timing.pose_timeout_s - frame_period_s);
  return options;
}

// The simulator adds a view to the maps every kMapUpdatePhysicsSteps while it drives, in which
// its robot advances about 1 mm a step (kDriveCorrectionPerStep of kMoveStep_m).
const double kViewSpacing_m = sim::kMapUpdatePhysicsSteps * sim::kDriveCorrectionPerStep * sim::kMoveStep_m;

std::string JoinIds(const std::vector<int>& ids) {
  std::string text;
  for (int id : ids) text += (text.empty() ? "" : ", ") + std::to_string(id);
  return text;
}

}  // namespace

TrackedStation::TrackedStation(TrackedStationParts parts, Clock& clock)
    : name_(std::move(parts.name)),
      room_(parts.room),
      obstacles_(std::move(parts.obstacles)),
      timing_(parts.timing),
      max_still_wait_s_(parts.max_still_wait_s),
      reset_confirm_frames_(parts.reset_confirm_frames),
      own_clock_(std::move(parts.own_clock)),
      clock_(own_clock_ ? *own_clock_ : clock),
      hardware_(std::move(parts.hardware)),
      tracker_(parts.layout, parts.intrinsics, WithReceptacle(parts.tracking, parts.room)),
      controller_(hardware_->robot().limits(), WithTiming(parts.control, parts.timing, parts.frame_period_s)) {}

TrackedStation::~TrackedStation() { hardware_->robot().Stop("station " + name_ + " shut down"); }

void TrackedStation::StopRobot(const std::string& cause) {
  {
    std::lock_guard lock(stop_cause_mutex_);
    last_stop_cause_ = cause;
  }
  ++stop_count_;
  controller_.RequestStop();
  hardware_->robot().Stop(cause);
}

void TrackedStation::ThrowIfStopped(const StopSignal& stop, std::uint64_t stops_before, const char* call) {
  if (!stop.raised() && stop_count_.load() == stops_before) return;
  std::string cause = stop.cause();
  if (cause.empty()) {
    std::lock_guard lock(stop_cause_mutex_);
    cause = last_stop_cause_;
  }
  episode_active_ = false;
  StopWheels();
  throw sim::StepAbandonedError(std::string(call) + " at station '" + name_ + "' stopped (" + cause +
                                "): the robot is halted and the episode is over");
}

void TrackedStation::StopWheels() {
  try {
    hardware_->robot().SetWheelSpeeds(0.0, 0.0);
  } catch (const RobotError& error) {
    hardware_->robot().Stop(std::string("the robot cannot be driven: ") + error.what());
  }
}

const TrackedScene& TrackedStation::TrackNextFrame() {
  CameraFrame frame;
  try {
    frame = hardware_->NextFrame();
  } catch (const CameraError& error) {
    episode_active_ = false;
    StopWheels();
    throw sim::StepAbandonedError("station '" + name_ + "': " + error.what() +
                                  "; the robot is halted and the episode is over");
  }
  scene_ = tracker_.Update(frame.bgr, frame.stamp_s);
  frame_bgr_ = std::move(frame.bgr);
  if (scene_.robot) {
    robot_pose_ = scene_.robot;
    robot_stamp_s_ = scene_.stamp_s;
  }
  for (const auto& [id, pose] : scene_.cubes) last_cube_poses_[id] = pose;
  return scene_;
}

std::string TrackedStation::WhatIsMissing(const TrackedScene& scene) const {
  std::set<int> seen;
  for (const TagDetection& detection : scene.detections) seen.insert(detection.id);
  std::string missing;
  const auto add = [&](const std::string& what) { missing += (missing.empty() ? "" : "; ") + what; };
  if (!scene.has_room_frame) {
    std::vector<int> unseen;
    for (const CornerTag& corner : tracker_.layout().corners) {
      if (!seen.count(corner.id)) unseen.push_back(corner.id);
    }
    add("no room frame (" + scene.room_frame_problem +
        (unseen.empty() ? "" : "; corner tags unseen: " + JoinIds(unseen)) + ")");
  }
  if (!scene.robot) {
    add("no robot: its tag " + std::to_string(tracker_.layout().robot.id) +
        (seen.count(tracker_.layout().robot.id) ? " is seen but not placed (no room frame or a bad size)"
                                                : " is unseen"));
  }
  if (scene.cubes.empty())
    add("no cubes: none of the cube tags " + JoinIds(tracker_.layout().cubes.ids) + " is tracked");
  if (const auto fault = hardware_->robot().Fault()) {
    add("the robot cannot be driven (" + *fault +
        "): put it down on the table, off its charger, and it gives control back");
  }
  return missing;
}

const sim::Observation& TrackedStation::Reset(sim::Environment& mirror, const StopSignal& stop) {
  const std::uint64_t stops_before = stop_count_.load();
  episode_active_ = false;
  const sim::EnvConfig& config = mirror.config();
  if (config.room_length != room_.room_length || config.room_width != room_.room_width) {
    throw sim::ConfigError("station '" + name_ + "' has a room of " + sim::FormatDoubleText(room_.room_length) + " x " +
                           sim::FormatDoubleText(room_.room_width) + " m; the request's config asks for " +
                           sim::FormatDoubleText(config.room_length) + " x " +
                           sim::FormatDoubleText(config.room_width) +
                           " m (room_length, room_width cannot be changed at a real station)");
  }
  StopWheels();
  hardware_->BeginEpisode();
  tracker_.Reset();
  robot_pose_.reset();
  last_cube_poses_.clear();
  const double start_s = clock_.now_s();
  if (const auto fault = hardware_->robot().Fault()) {
    // A robot picked up while the table is set gives control back once it is put down.
    spdlog::info("station {}: Reset waits for the robot to be drivable again: {}", name_, *fault);
  }
  int set_frames = 0;
  while (true) {
    ThrowIfStopped(stop, stops_before, "Reset");
    const TrackedScene& scene = TrackNextFrame();
    const bool set = scene.has_room_frame && scene.robot && !scene.cubes.empty() && !hardware_->robot().Fault();
    set_frames = set ? set_frames + 1 : 0;
    if (set_frames >= reset_confirm_frames_) break;
    if (clock_.now_s() - start_s > timing_.reset_timeout_s) {
      throw sim::EpisodeStateError("Reset at station '" + name_ + "': the table was not seen set within " +
                                   sim::FormatDoubleText(timing_.reset_timeout_s) +
                                   " s (timing.reset_timeout_s): " + WhatIsMissing(scene));
    }
  }
  const MirrorTable table = MirrorTableFromTracking(config, obstacles_, *scene_.robot, scene_.cubes);
  cube_index_by_tag_ = table.cube_index_by_tag;
  counted_deliveries_.clear();
  last_result_.info = sim::StepInfo{};
  inactivity_ = 0;
  const sim::Observation& observation = mirror.ResetToScene(table.scene);
  episode_active_ = true;
  spdlog::info("station {}: episode started with the robot at ({:.3f}, {:.3f}, {:.2f} rad) and {} cube{}", name_,
               table.scene.robot.x_m, table.scene.robot.y_m, table.scene.robot.heading_rad, table.scene.cubes.size(),
               table.scene.cubes.size() == 1 ? "" : "s");
  return observation;
}

ControlOutcome TrackedStation::Drive(const sim::ActionPlan& plan, const StopSignal& stop, std::uint64_t stops_before,
                                     int& ticks) {
  RobotDriver& robot = hardware_->robot();
  robot.Resume();
  controller_.Start(plan, clock_.now_s());
  views_along_the_way_.clear();
  double next_view_m = kViewSpacing_m;
  bool held_for_stale_pose = false;
  while (true) {
    ThrowIfStopped(stop, stops_before, "Step");
    TrackNextFrame();
    ++ticks;
    const double now_s = clock_.now_s();
    const ControlCommand command = controller_.Update(*robot_pose_, robot_stamp_s_, now_s);
    if (controller_.distance_driven_m() >= next_view_m) {
      views_along_the_way_.push_back(*robot_pose_);
      next_view_m += kViewSpacing_m;
    }
    if (command.outcome == ControlOutcome::kStopped) ThrowIfStopped(stop, stops_before, "Step");
    if (command.outcome != ControlOutcome::kActive) return command.outcome;
    if (command.pose_stale) {
      if (!held_for_stale_pose) {
        robot.Stop("station " + name_ + ": the robot's tracked pose is " +
                   sim::FormatDoubleText(now_s - robot_stamp_s_) + " s old (timing.pose_timeout_s " +
                   sim::FormatDoubleText(timing_.pose_timeout_s) + " s)");
        held_for_stale_pose = true;
      }
      continue;
    }
    if (held_for_stale_pose) {
      ThrowIfStopped(stop, stops_before, "Step");
      spdlog::info("station {}: fresh robot poses again, driving on", name_);
      robot.Resume();
      held_for_stale_pose = false;
    }
    try {
      robot.SetWheelSpeeds(command.wheels.left_m_per_s, command.wheels.right_m_per_s);
    } catch (const RobotError& error) {
      episode_active_ = false;
      robot.Stop(std::string("the robot cannot be driven: ") + error.what());
      throw sim::EpisodeStateError("Step at station '" + name_ + "': " + error.what() +
                                   "; the episode is over: Reset waits until the robot can be driven again");
    }
  }
}

void TrackedStation::WaitUntilStill(const StopSignal& stop, std::uint64_t stops_before, int& ticks) {
  StillnessWatch watch(timing_.still_time_s);
  const double start_s = clock_.now_s();
  while (true) {
    ThrowIfStopped(stop, stops_before, "Step");
    const TrackedScene& scene = TrackNextFrame();
    ++ticks;
    if (watch.Update(TrackedPoses{robot_pose_, scene.cubes}, scene.stamp_s)) return;
    if (clock_.now_s() - start_s > max_still_wait_s_) {
      spdlog::warn("station {}: the table did not keep still for {} s within {} s after the drive; taking it as it is",
                   name_, timing_.still_time_s, max_still_wait_s_);
      return;
    }
  }
}

const sim::StepResult& TrackedStation::Step(sim::Environment& mirror, int action, const StopSignal& stop) {
  if (!episode_active_) {
    throw sim::EpisodeStateError("Step at station '" + name_ + "': the episode has ended (or was stopped); call Reset");
  }
  const std::uint64_t stops_before = stop_count_.load();
  const sim::ActionPlan plan = mirror.PlanAction(action);
  ThrowIfStopped(stop, stops_before, "Step");
  const sim::EnvConfig& config = mirror.config();
  const sim::SceneSnapshot start = *mirror.Scene();

  int ticks = 0;
  const double start_s = clock_.now_s();
  const ControlOutcome outcome = Drive(plan, stop, stops_before, ticks);
  spdlog::debug("station {}: drive {} after {:.1f} s", name_, ControlOutcomeName(outcome), clock_.now_s() - start_s);
  StopWheels();
  const double distance_m = controller_.distance_driven_m();
  WaitUntilStill(stop, stops_before, ticks);
  hardware_->EndAction();

  // The table as tracked now, into the mirror; then the step scored as the simulator scores it.
  sim::StepInfo info;
  info.steps = last_result_.info.steps + 1;
  info.collision = outcome == ControlOutcome::kBlocked;
  // Nothing in the mirror has moved since the step began: its cubes are measured at the step's start.
  mirror.StartCubeRewards();
  mirror.SetRobotPose(ClampedIntoRoom(*robot_pose_, config.room_length, config.room_width));
  std::vector<int> delivered_tags;
  std::set<int> delivered;  // their mirror cube indices
  for (const auto& [tag_id, index] : cube_index_by_tag_) {
    if (counted_deliveries_.count(tag_id)) continue;
    const bool in_mirror = !start.cubes[index].removed;
    if (scene_.delivered_cubes.count(tag_id)) {
      if (last_cube_poses_.count(tag_id)) {
        mirror.SetCubePose(index, ClampedIntoRoom(last_cube_poses_.at(tag_id), config.room_length, config.room_width,
                                                  sim::kCubeWidth_m / 2));
      }
      delivered_tags.push_back(tag_id);
      delivered.insert(index);
    } else if (const auto tracked = scene_.cubes.find(tag_id); tracked != scene_.cubes.end()) {
      if (!in_mirror) spdlog::info("station {}: cube tag {} is back on the table; mirrored again", name_, tag_id);
      mirror.SetCubePose(index, ClampedIntoRoom(tracked->second, config.room_length, config.room_width,
                                                sim::kCubeWidth_m / 2));
    } else if (in_mirror) {
      spdlog::info("station {}: cube tag {} is no longer seen; out of play", name_, tag_id);
      mirror.RemoveCube(index);
      ++info.cubes_out_of_play;
    }
  }
  const sim::CubeStepOutcome cube_outcome = mirror.FinishCubeRewards(delivered);
  for (int index : cube_outcome.out_of_play) mirror.RemoveCube(index);
  for (int index : cube_outcome.delivered) mirror.RemoveCube(index);
  counted_deliveries_.insert(delivered_tags.begin(), delivered_tags.end());
  info.cubes_out_of_play += static_cast<int>(cube_outcome.out_of_play.size());
  info.cubes = static_cast<int>(cube_outcome.delivered.size());
  // The views along the way, as the simulator observes every 250 physics steps while it drives;
  // the rewards above were measured over the step's start, before any of them.
  const sim::Pose2 final_pose = ClampedIntoRoom(*robot_pose_, config.room_length, config.room_width);
  for (const sim::Pose2& view : views_along_the_way_) {
    mirror.SetRobotPose(ClampedIntoRoom(view, config.room_length, config.room_width));
    mirror.UpdateMapsFromCurrentPoses();
  }
  mirror.SetRobotPose(final_pose);
  // Into the held buffer: a copy without an allocation, beside a real step's seconds of driving.
  last_result_.observation = mirror.UpdateMapsFromCurrentPoses();

  const sim::SceneSnapshot end = *mirror.Scene();
  sim::StepEnd step_end;
  step_end.cube_reward = cube_outcome.reward;
  step_end.distance_m = distance_m;
  // A real robot has no waypoint bookkeeping of the simulator's kind: what it drove counts.
  step_end.completed_segments_m = distance_m;
  step_end.turn_rad = sim::HeadingDifference(start.robot.heading_rad, end.robot.heading_rad);
  for (const sim::CubeState& cube : end.cubes) step_end.remaining_cubes += cube.removed ? 0 : 1;
  sim::FinishStepInfo(config, last_result_.info, step_end, inactivity_, info);
  info.physics_steps = ticks;
  last_result_.info = info;
  episode_active_ = !info.done;
  spdlog::info("station {}: step {}: {} after {:.2f} m in {:.1f} s ({} frames), reward {:.3f}, {} delivered, {} left",
               name_, info.steps, ControlOutcomeName(outcome), distance_m, clock_.now_s() - start_s, ticks, info.reward,
               info.cubes, step_end.remaining_cubes);
  return last_result_;
}

std::string TrackedStation::CameraViewPng() const {
  if (frame_bgr_.empty()) return "";
  TrackingViewStyle style;
  style.room_length_m = room_.room_length;
  style.room_width_m = room_.room_width;
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", DrawTrackingView(frame_bgr_, scene_, tracker_, style), png)) return "";
  return std::string(png.begin(), png.end());
}

}  // namespace sam::bridge
