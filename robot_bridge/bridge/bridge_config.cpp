#include "robot_bridge/bridge/bridge_config.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include "server/sim/config.h"
#include "server/sim/explicit_scene.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

namespace {

// Where a value sits, for messages: "bridge config 'f.yaml': station 'table-1': key 'timing.x'".
struct Place {
  std::string origin;
  std::string station;  // "" above the stations

  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    std::string where = "bridge config '" + origin + "'";
    if (!station.empty()) where += ": station " + station;
    throw ConfigError(where + ": key '" + key + "': " + problem);
  }
};

std::string Quoted(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + sim::ExcerptForMessage(node.Scalar()) + "'";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  return "nothing";
}

void RequireOnlyKeys(const YAML::Node& map, const std::vector<std::string>& allowed, const Place& place,
                     const std::string& prefix) {
  for (const auto& entry : map) {
    const std::string key = entry.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string names;
      for (const auto& name : allowed) names += (names.empty() ? "" : ", ") + name;
      place.Fail(prefix + key, "unknown key" + sim::DidYouMean(key, allowed) + "; allowed: " + names);
    }
  }
}

std::string RequiredText(const YAML::Node& map, const std::string& key, const Place& place) {
  const YAML::Node value = map[key];
  if (!value) place.Fail(key, "missing");
  if (!value.IsScalar() || value.Scalar().empty()) place.Fail(key, "must be a non-empty text, got " + Quoted(value));
  return value.Scalar();
}

YAML::Node RequiredMap(const YAML::Node& map, const std::string& key, const Place& place) {
  const YAML::Node value = map[key];
  if (!value) place.Fail(key, "missing");
  if (!value.IsMap()) place.Fail(key, "must be a map of settings, got " + Quoted(value));
  return YAML::Clone(value);
}

double PositiveSeconds(const YAML::Node& map, const std::string& key, const Place& place, double fallback) {
  const YAML::Node value = map[key];
  if (!value) return fallback;
  double seconds = 0.0;
  if (!value.IsScalar() || !YAML::convert<double>::decode(value, seconds) || !(seconds > 0.0) || seconds > 1e6) {
    place.Fail("timing." + key, "must be a number of seconds in (0, 1e6], got " + Quoted(value));
  }
  return seconds;
}

bool IsDeviceIndex(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
}

std::string Resolved(const std::string& text, const std::filesystem::path& base_dir) {
  if (text.empty() || text.front() == '~') return text;
  const std::filesystem::path path(text);
  return path.is_absolute() ? text : (base_dir / path).lexically_normal().string();
}

// Makes `map[key]` absolute when it is a relative path.
void ResolvePathKey(YAML::Node map, const std::string& key, const std::filesystem::path& base_dir, const Place& place,
                    const std::string& prefix) {
  YAML::Node value = map[key];
  if (!value) return;
  if (!value.IsScalar() || value.Scalar().empty()) {
    place.Fail(prefix + key, "must be a path, got " + Quoted(value));
  }
  value = Resolved(value.Scalar(), base_dir);
}

StationConfig ParseStation(const YAML::Node& node, std::size_t index, const std::string& origin,
                           const std::filesystem::path& base_dir) {
  Place place{origin, "#" + std::to_string(index + 1)};
  if (!node.IsMap()) place.Fail("stations", "each station must be a map, got " + Quoted(node));
  StationConfig station;
  station.name = RequiredText(node, "name", place);
  place.station = "'" + sim::ExcerptForMessage(station.name) + "'";
  RequireOnlyKeys(node, {"name", "room", "camera", "tags", "robot", "timing", "tracking", "scene"}, place, "");

  station.room = RequiredText(node, "room", place);
  const std::vector<std::string> presets = sim::PresetNames();
  if (std::find(presets.begin(), presets.end(), station.room) == presets.end()) {
    std::string names;
    for (const auto& name : presets) names += (names.empty() ? "" : ", ") + name;
    place.Fail("room", "'" + sim::ExcerptForMessage(station.room) + "' is no simulation preset" +
                           sim::DidYouMean(station.room, presets) + "; allowed: " + names);
  }

  station.camera = RequiredMap(node, "camera", place);
  if (const YAML::Node source = station.camera["source"];
      source && source.IsScalar() && !IsDeviceIndex(source.Scalar()) && source.Scalar().rfind("/dev/", 0) != 0) {
    ResolvePathKey(station.camera, "source", base_dir, place, "camera.");
  }
  ResolvePathKey(station.camera, "calibration", base_dir, place, "camera.");

  station.robot = RequiredMap(node, "robot", place);
  ResolvePathKey(station.robot, "sdk_config", base_dir, place, "robot.");

  station.tags_path = Resolved(RequiredText(node, "tags", place), base_dir);
  if (node["scene"]) {
    station.scene_path = Resolved(RequiredText(node, "scene", place), base_dir);
    sim::ExplicitScene scene;
    try {
      scene = sim::LoadExplicitScene(station.scene_path.string());
    } catch (const sim::ConfigError& error) {
      place.Fail("scene", error.what());
    }
    const sim::EnvConfig preset = sim::PresetConfig(station.room);
    if (scene.room_length_m != preset.room_length || scene.room_width_m != preset.room_width) {
      place.Fail("scene", "the measured room is " + sim::FormatDoubleText(scene.room_length_m) + " x " +
                              sim::FormatDoubleText(scene.room_width_m) + " m, but room " + station.room + " is " +
                              sim::FormatDoubleText(preset.room_length) + " x " +
                              sim::FormatDoubleText(preset.room_width) + " m; measure the table the preset describes");
    }
    station.measured_obstacles = std::move(scene.obstacles);
  }
  if (const YAML::Node tracking = node["tracking"]) {
    if (!tracking.IsMap()) place.Fail("tracking", "must be a map of tracker settings, got " + Quoted(tracking));
    station.tracking = YAML::Clone(tracking);
  }

  if (const YAML::Node timing = node["timing"]) {
    if (!timing.IsMap()) place.Fail("timing", "must be a map of seconds, got " + Quoted(timing));
    RequireOnlyKeys(timing, {"pose_timeout_s", "action_timeout_s", "still_time_s", "reset_timeout_s"}, place,
                    "timing.");
    const StationTiming defaults;
    station.timing.pose_timeout_s = PositiveSeconds(timing, "pose_timeout_s", place, defaults.pose_timeout_s);
    station.timing.action_timeout_s = PositiveSeconds(timing, "action_timeout_s", place, defaults.action_timeout_s);
    station.timing.still_time_s = PositiveSeconds(timing, "still_time_s", place, defaults.still_time_s);
    station.timing.reset_timeout_s = PositiveSeconds(timing, "reset_timeout_s", place, defaults.reset_timeout_s);
  }
  return station;
}

}  // namespace

BridgeConfig ParseBridgeConfig(const std::string& yaml_text, const std::string& origin,
                               const std::filesystem::path& base_dir) {
  const Place top{origin, ""};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw ConfigError("bridge config '" + origin + "': not valid YAML at line " + std::to_string(error.mark.line + 1) +
                      ", column " + std::to_string(error.mark.column + 1) + ": " + error.msg);
  }
  if (!root.IsMap()) top.Fail("stations", "the file must be a map with a 'stations' list, got " + Quoted(root));
  RequireOnlyKeys(root, {"stations"}, top, "");
  const YAML::Node stations = root["stations"];
  if (!stations) top.Fail("stations", "missing");
  if (!stations.IsSequence() || stations.size() == 0) {
    top.Fail("stations", "must be a list of at least one station, got " + Quoted(stations));
  }
  BridgeConfig config;
  std::set<std::string> names;
  for (std::size_t index = 0; index < stations.size(); ++index) {
    StationConfig station = ParseStation(stations[index], index, origin, base_dir);
    if (!names.insert(station.name).second) {
      top.Fail("stations", "station name '" + station.name + "' is used twice; names must be unique");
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
