// The bridge config file: the stations one sam_robot_bridge serves, each a room with its
// camera, tag layout, robot and timing.
//   stations:
//     - name: table-1
//       room: SmallEmpty            # the simulation preset its mirror uses
//       camera: {source: "0", calibration: camera.yaml}
//       tags: tags.yaml
//       robot: {driver: vector, name: Vector-A1B2, sdk_config: ~/.anki_vector/sdk_config.ini}
//       timing: {pose_timeout_s: 0.5, action_timeout_s: 30, still_time_s: 0.5, reset_timeout_s: 60}
//       tracking: {decimate: 2}     # optional tracker tuning
// This is the file's one reader: sam_robot_bridge and `sam_bridge_tool track` both load it here, and
// every key goes through YamlFields. The camera, robot and tracking sections are parsed by the vision
// and robot parts (ParseCameraConfig, ParseRobotConfig, ParseTrackerOptions); this file checks the rest
// and resolves relative paths against the config file's folder.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "robot_bridge/config/config_error.h"
#include "server/sim/layout.h"

namespace sam::bridge {

struct StationTiming {
  double pose_timeout_s = 0.5;     // wheels stop when the newest pose is older than this
  double action_timeout_s = 30.0;  // a Step's drive gives up after this long
  double still_time_s = 0.5;       // the scene must not move this long before a Step returns
  double reset_timeout_s = 60.0;   // Reset waits this long for the robot and cubes to be seen
};

struct StationConfig {
  std::string name;
  std::string room;  // a simulation preset (sim::PresetNames)
  // As written, except that relative file paths are made absolute against the config's folder:
  // camera.source when it is not a device index, camera.calibration, robot.sdk_config (a path
  // starting with '~' is left to the robot part).
  YAML::Node camera;
  YAML::Node robot;
  YAML::Node tracking;              // the optional tracker tuning (the vision part parses it); IsNull() when absent
  std::filesystem::path tags_path;  // the tag layout file, absolute
  // Optional: a measured room (server/sim/explicit_scene.h JSON; its obstacles are what the mirror
  // is given, its robot and cubes are ignored); "" = the preset's walls and corner fillets.
  std::filesystem::path scene_path;
  std::vector<sim::Obstacle> measured_obstacles;  // scene_path's, read and checked once
  StationTiming timing;
};

struct BridgeConfig {
  std::filesystem::path path;           // the file it was read from ("" when built in code)
  std::vector<StationConfig> stations;  // at least one; names unique
};

// Throws ConfigError for an unreadable file, bad YAML (with its line), an unknown or
// missing key, a bad value, a room that is no preset (did you mean) or a repeated station name.
BridgeConfig LoadBridgeConfig(const std::filesystem::path& path);
// The same for YAML text; `origin` names it in messages and relative paths resolve against `base_dir`.
BridgeConfig ParseBridgeConfig(const std::string& yaml_text, const std::string& origin,
                               const std::filesystem::path& base_dir);

}  // namespace sam::bridge
