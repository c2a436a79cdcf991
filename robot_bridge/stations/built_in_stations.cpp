#include "robot_bridge/stations/built_in_stations.h"

#include <spdlog/spdlog.h>

#include "robot_bridge/config/config_error.h"
#include "robot_bridge/robots/vector_driver.h"
#include "robot_bridge/stations/camera_station_hardware.h"
#include "robot_bridge/stations/mirror_table.h"
#include "robot_bridge/vision/camera_config.h"
#include "robot_bridge/vision/camera_intrinsics.h"
#include "robot_bridge/vision/tag_layout.h"
#include "robot_bridge/vision/tracker_config.h"
#include "server/sim/explicit_scene.h"

namespace sam::bridge {

namespace {

// The station's paths are absolute already (LoadBridgeConfig resolves them).
const std::filesystem::path kResolvedPaths = std::filesystem::current_path();

RobotConfig FakeWorldRobot(const StationConfig& station) {
  if (!station.robot || station.robot.size() == 0) {
    YAML::Node simulated;
    simulated["driver"] = "simulated";
    return ParseRobotConfig(simulated, kResolvedPaths);
  }
  // A real station's robot section still gives its limits; its driver is replaced by the simulated one.
  RobotConfig robot = ParseRobotConfig(station.robot, kResolvedPaths);
  robot.driver = RobotDriverKind::kSimulated;
  return robot;
}

TrackedStationParts RealStationParts(const StationConfig& station, Clock& clock) {
  TrackedStationParts parts;
  parts.name = station.name;
  parts.room = sim::PresetConfig(station.room);
  parts.obstacles = station.scene_path.empty() ? RoomWallsAndFillets(parts.room) : station.measured_obstacles;
  parts.timing = station.timing;
  const CameraConfig camera = ParseCameraConfig(station.camera, kResolvedPaths);
  if (camera.calibration_path.empty()) {
    throw ConfigError(
        "key 'camera.calibration': missing; a real station needs the camera's calibration file "
        "(sam_bridge_tool calibrate writes one)");
  }
  parts.intrinsics = LoadCameraIntrinsics(camera.calibration_path);
  parts.frame_period_s = 1.0 / camera.frames_per_s;
  parts.layout = LoadTagLayout(station.tags_path);
  parts.tracking = ParseTrackerOptions(station.tracking);
  const RobotConfig robot = ParseRobotConfig(station.robot, kResolvedPaths);
  if (robot.driver != RobotDriverKind::kVector) {
    throw ConfigError("key 'robot.driver': '" + std::string(RobotDriverKindName(robot.driver)) +
                      "' drives no robot the camera can see; use 'vector', or run with --fake-world");
  }
  std::unique_ptr<RobotDriver> driver = ConnectVector(robot);
  std::unique_ptr<CameraSource> source = OpenCameraSource(camera, [&clock] { return clock.now_s(); });
  parts.hardware = std::make_unique<CameraStationHardware>(std::move(source), std::move(driver), clock,
                                                           station.timing.pose_timeout_s);
  return parts;
}

}  // namespace

TrackedStationParts FakeWorldStationParts(const StationConfig& station, const FakeWorldOptions& options, Clock& clock) {
  TrackedStationParts parts;
  parts.name = station.name;
  parts.room = sim::PresetConfig(station.room);
  parts.obstacles = RoomWallsAndFillets(parts.room);
  parts.timing = station.timing;
  parts.frame_period_s = 1.0 / options.frames_per_s;
  auto world = std::make_unique<FakeWorld>(parts.room, options, clock);
  parts.layout = world->station().layout;
  parts.intrinsics = world->station().intrinsics;
  parts.tracking = ParseTrackerOptions(station.tracking);
  parts.tracking.receptacle = world->station().receptacle;
  parts.hardware = std::move(world);
  return parts;
}

std::unique_ptr<TrackedStation> MakeTrackedStation(const StationConfig& station, const StationRunOptions& options,
                                                   Clock& clock) {
  try {
    if (options.fake_world) {
      FakeWorldOptions world;
      world.frames_per_s = kFakeWorldFramesPerSecond;
      world.robot = FakeWorldRobot(station);
      std::unique_ptr<Clock> own_clock = clock.ClockForOneStation();
      Clock& station_clock = own_clock ? *own_clock : clock;
      TrackedStationParts parts = FakeWorldStationParts(station, world, station_clock);
      parts.own_clock = std::move(own_clock);
      auto made = std::make_unique<TrackedStation>(std::move(parts), clock);
      spdlog::info("station {}: {}", station.name, made->hardware().Describe());
      return made;
    }
    auto made = std::make_unique<TrackedStation>(RealStationParts(station, clock), clock);
    spdlog::info("station {}: {}", station.name, made->hardware().Describe());
    return made;
  } catch (const std::exception& error) {
    throw ConfigError("station '" + station.name + "': " + error.what());
  }
}

BridgeConfig FakeWorldBridgeConfig() {
  BridgeConfig config;
  StationConfig station;
  station.name = "fake-table";
  station.room = "SmallEmpty";
  station.robot["driver"] = "simulated";
  config.stations.push_back(std::move(station));
  return config;
}

StationAssembly BuiltInStationAssembly() {
  StationAssembly assembly;
  assembly.make_station = [](const StationConfig& station, const StationRunOptions& options,
                             Clock& clock) -> std::unique_ptr<Station> {
    return MakeTrackedStation(station, options, clock);
  };
  assembly.fake_world_config = FakeWorldBridgeConfig;
  return assembly;
}

}  // namespace sam::bridge
