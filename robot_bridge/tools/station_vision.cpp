#include "robot_bridge/tools/station_vision.h"

#include <yaml-cpp/yaml.h>

#include <optional>
#include <vector>

#include "robot_bridge/config/config_error.h"
#include "robot_bridge/vision/tracker_config.h"
#include "server/sim/config.h"
#include "server/sim/constants.h"
#include "server/sim/layout.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

StationVision LoadStationVision(const std::filesystem::path& config_path, const std::string& station_name) {
  const std::string file = config_path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw ConfigError("cannot read bridge config '" + file + "'");
  } catch (const YAML::Exception& error) {
    throw ConfigError("bridge config '" + file + "' is not valid YAML: " + error.what());
  }
  const YAML::Node stations = root["stations"];
  if (!stations || !stations.IsSequence() || stations.size() == 0) {
    throw ConfigError(file + ": 'stations' must be a list of at least one station");
  }
  std::vector<std::string> names;
  std::optional<std::size_t> chosen_index;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const YAML::Node name = stations[i]["name"];
    if (!name || !name.IsScalar()) throw ConfigError(file + ": stations[" + std::to_string(i) + "] has no name");
    names.push_back(name.Scalar());
    if (!chosen_index && (station_name.empty() || name.Scalar() == station_name)) chosen_index = i;
  }
  if (!chosen_index) {
    throw ConfigError(file + ": no station named '" + sim::ExcerptForMessage(station_name) + "'" +
                      sim::DidYouMean(station_name, names) + "; stations: " + sim::JoinNames(names));
  }
  const YAML::Node chosen = stations[*chosen_index];
  StationVision station;
  station.name = chosen["name"].Scalar();
  const std::string where = file + ": station '" + station.name + "'";
  const std::filesystem::path base_dir = config_path.parent_path();

  const YAML::Node room = chosen["room"];
  if (!room || !room.IsScalar()) {
    throw ConfigError(where + ": 'room' must name a room preset (" + sim::JoinNames(sim::PresetNames()) + ")");
  }
  station.room_preset = room.Scalar();
  sim::EnvConfig preset;
  try {
    preset = sim::PresetConfig(station.room_preset);
  } catch (const std::exception& error) {
    throw ConfigError(where + ": room: " + error.what());
  }
  station.room_length_m = preset.room_length;
  station.room_width_m = preset.room_width;
  station.receptacle = {sim::ReceptacleCenter(preset.room_length, preset.room_width), sim::kReceptacleWidth_m / 2,
                        sim::kReceptacleWidth_m / 2};

  if (!chosen["camera"]) throw ConfigError(where + ": missing 'camera'");
  try {
    station.camera = ParseCameraConfig(chosen["camera"], base_dir);
  } catch (const ConfigError& error) {
    throw ConfigError(where + ": " + error.what());
  }
  const YAML::Node tags = chosen["tags"];
  if (!tags || !tags.IsScalar()) throw ConfigError(where + ": 'tags' must be the path of a tag layout file");
  const std::filesystem::path tags_path(tags.Scalar());
  station.layout = LoadTagLayout(tags_path.is_absolute() ? tags_path : base_dir / tags_path);
  try {
    station.tracking = ParseTrackerOptions(chosen["tracking"]);
  } catch (const ConfigError& error) {
    throw ConfigError(where + ": " + error.what());
  }
  station.tracking.receptacle = station.receptacle;
  return station;
}

}  // namespace sam::bridge
