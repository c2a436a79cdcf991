// The tag layout file of a station: which tags sit where, how big and how high.
//
//   family: tag36h11                 # optional, the default
//   corners:                         # four or more tags flat on the floor, at measured room positions
//     - {id: 0, size_m: 0.08, x_m: -0.45, y_m: -0.2, rotation_deg: 0}
//   robot: {id: 10, size_m: 0.04, height_m: 0.07, offset_x_m: 0.0, offset_y_m: 0.0, rotation_deg: 0}
//   cubes: {ids: [20, 21, 22], size_m: 0.035, height_m: 0.044}     # or id_range: [20, 29] (inclusive)
//
// Sizes are the edge of the tag's black square (the corners the detector reports), not counting
// the white border. Positions are in the room frame of the simulation (metres, origin at the room
// centre, x along the room's length). A tag's rotation is the direction, counter-clockwise from
// room +x, of its printed left-to-right axis (so rotation 0 = the printed tag's top points to +y).
// The robot tag's offset is the tag centre in the robot frame (x forward, y left) and its
// rotation is relative to the robot's heading.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "server/sim/geometry.h"

namespace sam::bridge {

struct CornerTag {
  int id = 0;
  double size_m = 0.0;
  sim::Vec2 center_m;  // on the floor
  double rotation_rad = 0.0;
};

struct RobotTag {
  int id = 0;
  double size_m = 0.0;
  double height_m = 0.0;      // tag surface above the floor
  sim::Vec2 offset_m;         // tag centre in the robot frame
  double rotation_rad = 0.0;  // tag heading minus robot heading
};

struct CubeTags {
  std::vector<int> ids;
  double size_m = 0.0;
  double height_m = 0.0;
};

struct TagLayout {
  std::string family = "tag36h11";
  std::vector<CornerTag> corners;
  RobotTag robot;
  CubeTags cubes;

  const CornerTag* FindCorner(int id) const;
  bool IsCube(int id) const;
};

// Throws ConfigError naming the file, the entry and what is allowed: unknown keys, missing
// or impossible values, fewer than four corner tags, repeated ids, ids outside the family.
TagLayout LoadTagLayout(const std::filesystem::path& path);
// `source_name` names the origin in messages (a file name).
TagLayout ParseTagLayout(const YAML::Node& root, const std::string& source_name);

}  // namespace sam::bridge
