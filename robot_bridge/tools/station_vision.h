// What `sam_bridge_tool track` needs of one station of a bridge config: its camera section, its
// tag layout, its room (a simulation preset: the room's size and receptacle) and its optional
// tracking section.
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

// `station_name` empty: the first station. Throws ConfigError naming the file, the station
// and the entry (an unknown station lists the known ones; an unknown room preset lists the presets).
StationVision LoadStationVision(const std::filesystem::path& config_path, const std::string& station_name);

}  // namespace sam::bridge
