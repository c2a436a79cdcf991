// What `sam_bridge_tool track` needs of one station of a bridge config: its camera section, its
// tag layout, its room (a simulation preset: the room's size and receptacle) and its optional
// tracking section. The file is read by LoadBridgeConfig, as sam_robot_bridge reads it, and the
// sections by the vision part's parsers the bridge's stations use.
#pragma once

#include <filesystem>
#include <string>

#include "robot_bridge/vision/camera_config.h"
#include "robot_bridge/vision/scene_tracker.h"
#include "robot_bridge/vision/tag_layout.h"

namespace sam::bridge {

struct StationVision {
  std::string name;
  std::string room_preset;
  double room_length_m = 0.0;
  double room_width_m = 0.0;
  ReceptacleRegion receptacle;
  CameraConfig camera;
  TagLayout layout;
  TrackerOptions tracking;  // receptacle filled in from the room
};

// `station_name` empty: the first station. Throws ConfigError naming the file, the station and
// the key: LoadBridgeConfig's for the whole file, and for an unknown station one that lists the
// known ones.
StationVision LoadStationVision(const std::filesystem::path& config_path, const std::string& station_name);

}  // namespace sam::bridge
