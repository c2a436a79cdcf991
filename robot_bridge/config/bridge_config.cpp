#include "robot_bridge/config/bridge_config.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "robot_bridge/config/yaml_fields.h"
#include "server/sim/config.h"
#include "server/sim/explicit_scene.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

namespace {

bool IsDeviceIndex(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
}

std::string Resolved(const std::string& text, const std::filesystem::path& base_dir) {
  if (text.empty() || text.front() == '~') return text;
  const std::filesystem::path path(text);
  return path.is_absolute() ? text : (base_dir / path).lexically_normal().string();
}

// Makes `section[key]`, a path read through `fields`, absolute when it is relative.
void ResolvePathKey(YAML::Node& section, const YamlFields& fields, const std::string& key,
                    const std::filesystem::path& base_dir) {
  if (const std::optional<std::string> text = fields.OptionalString(key)) section[key] = Resolved(*text, base_dir);
}

StationConfig ParseStation(const YAML::Node& node, std::size_t index, const std::string& origin,
                           const std::filesystem::path& base_dir) {
  const std::string file = "bridge config '" + origin + "'";
  StationConfig station;
  station.name = YamlFields(node, file + ": station #" + std::to_string(index + 1), "").RequiredString("name");
  const YamlFields fields(node, file + ": station '" + sim::ExcerptForMessage(station.name) + "'", "");
  fields.RejectUnknownKeys({"name", "room", "camera", "tags", "robot", "timing", "tracking", "scene"});

  station.room = fields.RequiredChoice("room", sim::PresetNames());

  const YamlFields camera = fields.RequiredMap("camera");
  station.camera = YAML::Clone(camera.node());
  if (const std::optional<std::string> source = camera.OptionalString("source");
      source && !IsDeviceIndex(*source) && source->rfind("/dev/", 0) != 0) {
    ResolvePathKey(station.camera, camera, "source", base_dir);
  }
  ResolvePathKey(station.camera, camera, "calibration", base_dir);

  const YamlFields robot = fields.RequiredMap("robot");
  station.robot = YAML::Clone(robot.node());
  ResolvePathKey(station.robot, robot, "sdk_config", base_dir);

  station.tags_path = Resolved(fields.RequiredString("tags"), base_dir);
  if (const std::optional<std::string> scene_path = fields.OptionalString("scene")) {
    station.scene_path = Resolved(*scene_path, base_dir);
    sim::ExplicitScene scene;
    try {
      scene = sim::LoadExplicitScene(station.scene_path.string());
    } catch (const sim::ConfigError& error) {
      throw ConfigError(fields.KeyName("scene") + ": " + error.what());
    }
    const sim::EnvConfig preset = sim::PresetConfig(station.room);
    if (scene.room_length_m != preset.room_length || scene.room_width_m != preset.room_width) {
      throw ConfigError(fields.KeyName("scene") + ": the measured room is " +
                        sim::FormatDoubleText(scene.room_length_m) + " x " + sim::FormatDoubleText(scene.room_width_m) +
                        " m, but room " + station.room + " is " + sim::FormatDoubleText(preset.room_length) + " x " +
                        sim::FormatDoubleText(preset.room_width) + " m; measure the table the preset describes");
    }
    station.measured_obstacles = std::move(scene.obstacles);
  }
  if (const std::optional<YamlFields> tracking = fields.OptionalMap("tracking")) {
    station.tracking = YAML::Clone(tracking->node());
  }

  if (const std::optional<YamlFields> timing = fields.OptionalMap("timing")) {
    timing->RejectUnknownKeys({"pose_timeout_s", "action_timeout_s", "still_time_s", "reset_timeout_s"});
    const NumberRange seconds{0.0, 1e6, true};
    StationTiming& times = station.timing;
    times.pose_timeout_s = timing->OptionalDoubleIn("pose_timeout_s", seconds).value_or(times.pose_timeout_s);
    times.action_timeout_s = timing->OptionalDoubleIn("action_timeout_s", seconds).value_or(times.action_timeout_s);
    times.still_time_s = timing->OptionalDoubleIn("still_time_s", seconds).value_or(times.still_time_s);
    times.reset_timeout_s = timing->OptionalDoubleIn("reset_timeout_s", seconds).value_or(times.reset_timeout_s);
  }
  return station;
}

}  // namespace

BridgeConfig ParseBridgeConfig(const std::string& yaml_text, const std::string& origin,
                               const std::filesystem::path& base_dir) {
  const std::string file = "bridge config '" + origin + "'";
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw ConfigError(file + ": not valid YAML at line " + std::to_string(error.mark.line + 1) + ", column " +
                      std::to_string(error.mark.column + 1) + ": " + error.msg);
  }
  if (!root.IsMap()) {
    throw ConfigError(file + ": the file must be a mapping with a 'stations' list, got " + DescribeYamlValue(root));
  }
  const YamlFields top(root, file, "");
  top.RejectUnknownKeys({"stations"});
  const YAML::Node stations = top.RequiredList("stations");
  if (stations.size() == 0) top.Fail("stations", "must be a list of at least one station, got an empty list");
  BridgeConfig config;
  std::set<std::string> names;
  for (std::size_t index = 0; index < stations.size(); ++index) {
    StationConfig station = ParseStation(stations[index], index, origin, base_dir);
    if (!names.insert(station.name).second) {
      throw ConfigError(file + ": station name '" + sim::ExcerptForMessage(station.name) +
                        "' is used twice; names must be unique");
    }
    config.stations.push_back(std::move(station));
  }
  return config;
}

BridgeConfig LoadBridgeConfig(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw ConfigError("bridge config '" + path.string() + "': cannot be read");
  std::ostringstream text;
  text << file.rdbuf();
  const std::filesystem::path absolute = std::filesystem::absolute(path);
  BridgeConfig config = ParseBridgeConfig(text.str(), path.string(), absolute.parent_path());
  config.path = path;
  return config;
}

}  // namespace sam::bridge
