#include "robot_bridge/vision/tag_layout.h"

#include <algorithm>
#include <map>

#include "robot_bridge/config/config_error.h"
#include "robot_bridge/config/yaml_fields.h"
#include "robot_bridge/vision/tag_family.h"
#include "server/sim/text_values.h"

namespace sam::bridge {
namespace {

constexpr int kMinCornerTags = 4;
constexpr int kMaxCubeTags = 1000;

double ReadRotation_rad(const YamlFields& fields) {
  return sim::DegreesToRadians(fields.OptionalDouble("rotation_deg", 0.0));
}

double ReadHeight_m(const YamlFields& fields) {
  const double height_m = fields.RequiredDouble("height_m");
  if (height_m < 0.0) {
    fields.Fail("height_m", "must be >= 0 (above the floor), got " + sim::FormatDoubleText(height_m));
  }
  return height_m;
}

CubeTags ReadCubes(const YamlFields& fields) {
  fields.RejectUnknownKeys({"ids", "id_range", "size_m", "height_m"});
  CubeTags cubes;
  if (fields.Has("ids") == fields.Has("id_range")) {
    throw ConfigError(fields.where() + " needs exactly one of 'ids' (a list) or 'id_range' ([first, last])");
  }
  if (fields.Has("ids")) {
    cubes.ids = fields.RequiredIntList("ids");
  } else {
    const std::vector<int> range = fields.RequiredIntList("id_range");
    if (range.size() != 2 || range[0] > range[1] || range[1] - range[0] >= kMaxCubeTags) {
      fields.Fail("id_range",
                  "must be [first, last] with first <= last and at most " + std::to_string(kMaxCubeTags) + " ids");
    }
    for (int id = range[0]; id <= range[1]; ++id) cubes.ids.push_back(id);
  }
  if (cubes.ids.empty()) throw ConfigError(fields.where() + " lists no cube ids");
  cubes.size_m = fields.RequiredDouble("size_m", 0.0);
  cubes.height_m = ReadHeight_m(fields);
  return cubes;
}

}  // namespace

const CornerTag* TagLayout::FindCorner(int id) const {
  for (const CornerTag& corner : corners) {
    if (corner.id == id) return &corner;
  }
  return nullptr;
}

bool TagLayout::IsCube(int id) const { return std::find(cubes.ids.begin(), cubes.ids.end(), id) != cubes.ids.end(); }

TagLayout ParseTagLayout(const YAML::Node& root, const std::string& source_name) {
  const YamlFields top(root, source_name, "");
  top.RejectUnknownKeys({"family", "corners", "robot", "cubes"});
  TagLayout layout;
  if (const auto family = top.OptionalString("family")) {
    try {
      TagFamily check(*family);
    } catch (const ConfigError& error) {
      throw ConfigError(source_name + ": family: " + error.what());
    }
    layout.family = *family;
  }
  const TagFamily family(layout.family);

  const YAML::Node corners = root["corners"];
  if (!corners || !corners.IsSequence()) {
    throw ConfigError(source_name + ": 'corners' must be a list of corner tags {id, size_m, x_m, y_m}");
  }
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const YamlFields fields(corners[i], source_name, "corners[" + std::to_string(i) + "]");
    fields.RejectUnknownKeys({"id", "size_m", "x_m", "y_m", "rotation_deg"});
    CornerTag corner;
    corner.id = fields.RequiredInt("id");
    corner.size_m = fields.RequiredDouble("size_m", 0.0);
    corner.center_m = {fields.RequiredDouble("x_m"), fields.RequiredDouble("y_m")};
    corner.rotation_rad = ReadRotation_rad(fields);
    layout.corners.push_back(corner);
  }
  if (static_cast<int>(layout.corners.size()) < kMinCornerTags) {
    throw ConfigError(source_name + ": 'corners' lists " + std::to_string(layout.corners.size()) +
                      " tags; the room frame needs at least " + std::to_string(kMinCornerTags));
  }

  const YamlFields robot = top.RequiredMap("robot");
  robot.RejectUnknownKeys({"id", "size_m", "height_m", "offset_x_m", "offset_y_m", "rotation_deg"});
  layout.robot.id = robot.RequiredInt("id");
  layout.robot.size_m = robot.RequiredDouble("size_m", 0.0);
  layout.robot.height_m = ReadHeight_m(robot);
  layout.robot.offset_m = {robot.OptionalDouble("offset_x_m", 0.0), robot.OptionalDouble("offset_y_m", 0.0)};
  layout.robot.rotation_rad = ReadRotation_rad(robot);

  layout.cubes = ReadCubes(top.RequiredMap("cubes"));

  std::map<int, std::string> users;
  auto claim = [&](int id, const std::string& user) {
    if (id < 0 || id >= family.num_codes()) {
      throw ConfigError(source_name + ": " + user + " has id " + std::to_string(id) + "; " + layout.family +
                        " has ids 0 to " + std::to_string(family.num_codes() - 1));
    }
    const auto [it, inserted] = users.emplace(id, user);
    if (!inserted) {
      throw ConfigError(source_name + ": tag id " + std::to_string(id) + " is used twice (" + it->second + " and " +
                        user + "); every tag needs its own id");
    }
  };
  for (std::size_t i = 0; i < layout.corners.size(); ++i) {
    claim(layout.corners[i].id, "corners[" + std::to_string(i) + "]");
  }
  claim(layout.robot.id, "robot");
  for (int id : layout.cubes.ids) claim(id, "cubes");
  return layout;
}

TagLayout LoadTagLayout(const std::filesystem::path& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw ConfigError("cannot read tag layout file '" + path.string() + "'");
  } catch (const YAML::Exception& error) {
    throw ConfigError("tag layout file '" + path.string() + "' is not valid YAML: " + error.what());
  }
  return ParseTagLayout(root, path.string());
}

}  // namespace sam::bridge
