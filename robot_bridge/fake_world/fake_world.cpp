#include "robot_bridge/fake_world/fake_world.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "robot_bridge/stations/mirror_table.h"
#include "server/sim/constants.h"
#include "server/sim/layout.h"
#include "server/sim/random.h"
#include "server/sim/rewards.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

namespace {

const FakeWorldOptions& Checked(const FakeWorldOptions& options) {
  if (!(options.frames_per_s > 0.0 && options.frames_per_s <= 1000.0)) {
    throw std::invalid_argument("fake world: frames_per_s " + sim::FormatDoubleText(options.frames_per_s) +
                                " must be in (0, 1000]");
  }
  return options;
}

constexpr int kMaxTableDraws = 1000;
constexpr double kMaxAdvance_s = 0.5;

}  // namespace

bool FakeWorld::ClearOfCornerTags(const sim::RoomLayout& layout) const {
  for (const CornerTag& corner : station_.layout.corners) {
    const double tag_reach_m = corner.size_m / std::sqrt(2.0);
    if (sim::Distance(layout.robot_start.position(), corner.center_m) < tag_reach_m + sim::kRobotRadius_m) return false;
    for (const sim::Pose2& cube : layout.cube_starts) {
      if (sim::Distance(cube.position(), corner.center_m) < tag_reach_m + sim::kCubeWidth_m / std::sqrt(2.0))
        return false;
    }
  }
  return true;
}

SyntheticStation FakeWorldStation(const sim::EnvConfig& room) {
  TabletopRoom tabletop;
  tabletop.length_m = room.room_length;
  tabletop.width_m = room.room_width;
  tabletop.receptacle_center_m = sim::ReceptacleCenter(room.room_length, room.room_width);
  tabletop.receptacle_width_m = sim::kReceptacleWidth_m;
  tabletop.wall_height_m = sim::kWallHeight_m;
  return MakeSyntheticStation(tabletop, room.num_cubes, sim::kRobotHeight_m, sim::kCubeWidth_m);
}

FakeWorld::FakeWorld(const sim::EnvConfig& room, const FakeWorldOptions& options, Clock& clock)
    : room_(room),
      options_(Checked(options)),
      clock_(clock),
      world_(room),
      station_(FakeWorldStation(room)),
      camera_(station_.intrinsics, station_.pose, station_.room, station_.layout, options.camera),
      plant_(world_),
      world_time_s_(clock.now_s()),
      next_frame_s_(clock.now_s() + 1.0 / options_.frames_per_s) {
  RobotConfig robot = options.robot;
  if (robot.name.empty()) robot.name = "simulated robot";
  robot_ = std::make_unique<SimulatedDiffDriveRobot>(robot, plant_);
  BeginEpisode();
}

void FakeWorld::BeginEpisode() {
  sim::ExplicitScene table;
  if (next_table_) {
    table = *next_table_;
    next_table_.reset();
  } else {
    // A person setting the table puts nothing inside an obstacle and leaves the floor's corner
    // tags uncovered.
    sim::EnvConfig table_rule = room_;
    table_rule.spawn_clear_of_obstacles = true;
    sim::Random random(options_.seed + episodes_);
    sim::RoomLayout layout = sim::GenerateRoomLayout(table_rule, random);
    for (int attempt = 1; attempt < kMaxTableDraws && !ClearOfCornerTags(layout); ++attempt) {
      layout = sim::GenerateRoomLayout(table_rule, random);
    }
    table.room_length_m = room_.room_length;
    table.room_width_m = room_.room_width;
    table.obstacles = RoomWallsAndFillets(room_);
    table.robot = layout.robot_start;
    table.cubes = layout.cube_starts;
  }
  ++episodes_;
  world_.ResetToScene(table);
  plant_.Restart();
}

cv::Mat FakeWorld::Render() {
  const sim::SceneSnapshot scene = *world_.Scene();
  std::map<int, sim::Pose2> cubes;
  for (std::size_t c = 0; c < scene.cubes.size(); ++c) {
    const int tag_id = TagOfCube(static_cast<int>(c));
    if (!scene.cubes[c].removed && !hidden_cubes_.count(tag_id)) cubes.emplace(tag_id, scene.cubes[c].pose);
  }
  return camera_.Render(robot_hidden_ ? std::nullopt : std::optional<sim::Pose2>(scene.robot), cubes);
}

CameraFrame FakeWorld::NextFrame() {
  const double period_s = 1.0 / options_.frames_per_s;
  clock_.SleepFor(next_frame_s_ - clock_.now_s());
  const double now_s = clock_.now_s();
  // The world keeps up with the clock (on the system clock a frame may come late); after an idle
  // wait, the robot's wheels stopped, it need not simulate all of it.
  robot_->Advance(std::clamp(now_s - world_time_s_, 0.0, kMaxAdvance_s));
  world_time_s_ = now_s;
  next_frame_s_ = std::max(next_frame_s_ + period_s, now_s);
  if (person_) person_(*this, now_s);
  return CameraFrame{Render(), now_s};
}

void FakeWorld::EndAction() {
  const sim::SceneSnapshot scene = *world_.Scene();
  for (std::size_t c = 0; c < scene.cubes.size(); ++c) {
    const sim::CubeState& cube = scene.cubes[c];
    if (cube.removed) continue;
    if (sim::CubeInReceptacle(cube.pose.position(), room_.room_length, room_.room_width) ||
        sim::CubeOutOfPlay(cube.z_m)) {
      spdlog::info("fake world: cube tag {} taken away ({})", TagOfCube(static_cast<int>(c)),
                   sim::CubeOutOfPlay(cube.z_m) ? "out of play" : "in the receptacle");
      world_.RemoveCube(static_cast<int>(c));
    }
  }
}

void FakeWorld::SetCubeHidden(int tag_id, bool hidden) {
  if (hidden) {
    hidden_cubes_.insert(tag_id);
  } else {
    hidden_cubes_.erase(tag_id);
  }
}

void FakeWorld::PlaceCube(int tag_id, const sim::Pose2& pose) {
  world_.SetCubePose(tag_id - kSyntheticFirstCubeTagId, pose);
}

std::string FakeWorld::Describe() const {
  return "fake world of a " + sim::FormatDoubleText(room_.room_length) + " x " +
         sim::FormatDoubleText(room_.room_width) + " m room, " + sim::FormatDoubleText(options_.frames_per_s) +
         " frames/s";
}

}  // namespace sam::bridge
