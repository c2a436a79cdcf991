#include "robot_bridge/tools/station_vision.h"

#include <vector>

#include "robot_bridge/config/bridge_config.h"
#include "robot_bridge/config/config_error.h"
#include "robot_bridge/vision/tracker_config.h"
#include "server/sim/config.h"
#include "server/sim/constants.h"
#include "server/sim/layout.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

namespace {

// LoadBridgeConfig has made the station's paths absolute.
const std::filesystem::path kResolvedPaths = std::filesystem::current_path();

const StationConfig& ChosenStation(const BridgeConfig& config, const std::string& station_name,
                                   const std::string& file) {
  if (station_name.empty()) return config.stations.front();
  std::vector<std::string> names;
  for (const StationConfig& station : config.stations) {
    if (station.name == station_name) return station;
    names.push_back(station.name);
  }
  throw ConfigError(file + ": no station named '" + sim::ExcerptForMessage(station_name) + "'" +
                    sim::DidYouMean(station_name, names) + "; stations: " + sim::JoinNames(names));
}

}  // namespace

StationVision LoadStationVision(const std::filesystem::path& config_path, const std::string& station_name) {
  const BridgeConfig config = LoadBridgeConfig(config_path);
  const std::string file = "bridge config '" + config_path.string() + "'";
  const StationConfig& chosen = ChosenStation(config, station_name, file);
  StationVision station;
  station.name = chosen.name;
  station.room_preset = chosen.room;
  const sim::EnvConfig preset = sim::PresetConfig(chosen.room);
  station.room_length_m = preset.room_length;
  station.room_width_m = preset.room_width;
  station.receptacle = {sim::ReceptacleCenter(preset.room_length, preset.room_width), sim::kReceptacleWidth_m / 2,
                        sim::kReceptacleWidth_m / 2};
  // The sections the bridge's station parses itself, parsed as it does; their messages name the
  // section and key, so the file and station go in front.
  try {
    station.camera = ParseCameraConfig(chosen.camera, kResolvedPaths);
    station.layout = LoadTagLayout(chosen.tags_path);
    station.tracking = ParseTrackerOptions(chosen.tracking);
  } catch (const ConfigError& error) {
    throw ConfigError(file + ": station '" + sim::ExcerptForMessage(chosen.name) + "': " + error.what());
  }
  station.tracking.receptacle = station.receptacle;
  return station;
}

}  // namespace sam::bridge
