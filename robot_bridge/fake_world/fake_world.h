// The "real world" of sam_robot_bridge --fake-world: a second simulation of the station's room
// (walls and corner fillets, a seeded table each episode), seen by a synthetic overhead camera
// (tag36h11 tags on the robot, the cubes and the floor corners; lens distortion, blur, noise) and
// driven by a simulated differential-drive robot whose body is the simulation's robot under
// physics. Time is the station's clock: each frame advances the world by one frame period of it,
// so on a simulated clock the world runs as fast as the machine allows.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "robot_bridge/bridge/clock.h"
#include "robot_bridge/fake_world/physics_plant.h"
#include "robot_bridge/fake_world/simulated_diff_drive_robot.h"
#include "robot_bridge/fake_world/synthetic_station.h"
#include "robot_bridge/fake_world/synthetic_tabletop_camera.h"
#include "robot_bridge/robots/robot_config.h"
#include "robot_bridge/stations/station_hardware.h"
#include "server/sim/config.h"
#include "server/sim/environment.h"
#include "server/sim/explicit_scene.h"
#include "server/sim/layout.h"

namespace sam::bridge {

struct FakeWorldOptions {
  double frames_per_s = 10.0;  // of the clock's time; one control tick per frame
  std::uint64_t seed = 1;      // episode k's table is drawn from seed + k
  RobotConfig robot;           // its limits and simulated departures (latency, noise)
  // A sharper image is not worth its time here. The robot's body is drawn shorter than its
  // collision body (its front 4 cm ahead of its origin, not 5.65 cm): seen in perspective, the
  // taller robot would hide the white border of the tag of a cube pressed against its blade.
  SyntheticCameraOptions camera{.supersample = 1, .robot_length_m = 0.08, .robot_width_m = 0.06};
};

class FakeWorld final : public StationHardware {
 public:
  // `room` is the station's preset (its num_cubes is the table's). Throws sim::ConfigError for a
  // bad room, std::invalid_argument for frames_per_s outside (0, 1000].
  FakeWorld(const sim::EnvConfig& room, const FakeWorldOptions& options, Clock& clock);

  // Waits until the next frame is due (one frame period after the last), advances the world to
  // the clock's time (the robot obeys its wheels), then renders it.
  CameraFrame NextFrame() override;
  RobotDriver& robot() override { return *robot_; }
  // Lays the next seeded table (or the one given to SetNextTable); what is hidden stays hidden.
  void BeginEpisode() override;
  // Takes away the cubes pushed into the receptacle or out of play.
  void EndAction() override;
  std::string Describe() const override;

  // --- What a person at the table could do (for tests) ------------------------------------
  // The next episode's table instead of a drawn one (its obstacles may differ from the room's:
  // a box the mirror does not know blocks the robot).
  void SetNextTable(const sim::ExplicitScene& table) { next_table_ = table; }
  // A hand over a cube or the robot: the camera does not see it while hidden.
  void SetCubeHidden(int tag_id, bool hidden);
  void SetRobotHidden(bool hidden) { robot_hidden_ = hidden; }
  // Puts a cube (by tag) at `pose` in the world, taken away or not.
  void PlaceCube(int tag_id, const sim::Pose2& pose);
  // Called before each frame is rendered, with the clock's time: a scripted person at the table.
  void SetBeforeEachFrame(std::function<void(FakeWorld&, double now_s)> person) { person_ = std::move(person); }

  sim::Environment& world() { return world_; }
  const SyntheticStation& station() const { return station_; }
  SyntheticTabletopCamera& camera() { return camera_; }
  int TagOfCube(int world_index) const { return kSyntheticFirstCubeTagId + world_index; }
  cv::Mat Render();  // the camera's view of the world now

 private:
  bool ClearOfCornerTags(const sim::RoomLayout& layout) const;

  const sim::EnvConfig room_;
  const FakeWorldOptions options_;
  Clock& clock_;
  sim::Environment world_;
  SyntheticStation station_;
  SyntheticTabletopCamera camera_;
  PhysicsPlant plant_;
  std::unique_ptr<SimulatedDiffDriveRobot> robot_;
  double world_time_s_;  // the clock's time the world has been advanced to
  double next_frame_s_;  // when the next frame is due
  std::uint64_t episodes_ = 0;
  std::optional<sim::ExplicitScene> next_table_;
  std::set<int> hidden_cubes_;
  bool robot_hidden_ = false;
  std::function<void(FakeWorld&, double now_s)> person_;
};

// The synthetic station (camera, tag layout) of `room`'s fake world.
SyntheticStation FakeWorldStation(const sim::EnvConfig& room);

}  // namespace sam::bridge
