// The bridge config: a full file parses with its paths made absolute; every mistake is refused
// naming the file, the station and the key.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "robot_bridge/config/bridge_config.h"
#include "robot_bridge/config/config_error.h"
#include "server/sim/explicit_scene.h"
#include "tests/server/sim/scenes.h"

namespace sam::bridge {
namespace {

const char* const kTwoStations = R"(
stations:
  - name: table-1
    room: SmallEmpty
    camera: {source: "0", calibration: calib/camera.yaml}
    tags: tags.yaml
    robot: {driver: vector, name: Vector-A1B2, sdk_config: ~/.anki_vector/sdk_config.ini,
            max_wheel_speed_m_per_s: 0.15}
    timing: {pose_timeout_s: 0.25, action_timeout_s: 20}
  - name: table-2
    room: SmallColumns
    camera: {source: clips/table2.mp4, calibration: /etc/sam/camera.yaml}
    tags: /etc/sam/tags.yaml
    robot: {driver: simulated, sdk_config: robots/sdk_config.ini}
)";

// The message of the ConfigError that parsing `yaml` throws ("" when it does not).
std::string ErrorOf(const std::string& yaml) {
  try {
    ParseBridgeConfig(yaml, "stations.yaml", "/srv/bridge");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

std::string Station(const std::string& extra_keys, const std::string& room = "SmallEmpty") {
  return "stations:\n  - name: table-1\n    room: " + room +
         "\n    camera: {source: \"0\"}\n    tags: tags.yaml\n    robot: {driver: simulated}\n" + extra_keys;
}

TEST(BridgeConfig, StationsParseWithPathsAgainstTheConfigFolder) {
  const BridgeConfig config = ParseBridgeConfig(kTwoStations, "stations.yaml", "/srv/bridge");
  ASSERT_EQ(config.stations.size(), 2u);
  const StationConfig& first = config.stations[0];
  EXPECT_EQ(first.name, "table-1");
  EXPECT_EQ(first.room, "SmallEmpty");
  EXPECT_EQ(first.camera["source"].as<std::string>(), "0");  // a device index stays
  EXPECT_EQ(first.camera["calibration"].as<std::string>(), "/srv/bridge/calib/camera.yaml");
  EXPECT_EQ(first.tags_path, "/srv/bridge/tags.yaml");
  EXPECT_EQ(first.robot["sdk_config"].as<std::string>(), "~/.anki_vector/sdk_config.ini");  // for the robot part
  EXPECT_EQ(first.robot["max_wheel_speed_m_per_s"].as<double>(), 0.15);
  EXPECT_DOUBLE_EQ(first.timing.pose_timeout_s, 0.25);
  EXPECT_DOUBLE_EQ(first.timing.action_timeout_s, 20.0);
  EXPECT_DOUBLE_EQ(first.timing.still_time_s, StationTiming{}.still_time_s);  // defaults fill the rest
  const StationConfig& second = config.stations[1];
  EXPECT_EQ(second.camera["source"].as<std::string>(), "/srv/bridge/clips/table2.mp4");
  EXPECT_EQ(second.camera["calibration"].as<std::string>(), "/etc/sam/camera.yaml");
  EXPECT_EQ(second.tags_path, "/etc/sam/tags.yaml");
  EXPECT_EQ(second.robot["sdk_config"].as<std::string>(), "/srv/bridge/robots/sdk_config.ini");
}

TEST(BridgeConfig, TheOptionalTrackingSectionIsKeptForTheVisionPart) {
  const BridgeConfig config =
      ParseBridgeConfig(Station("    tracking: {decimate: 3}\n"), "stations.yaml", "/srv/bridge");
  EXPECT_EQ(config.stations[0].tracking["decimate"].as<double>(), 3.0);
  EXPECT_TRUE(ParseBridgeConfig(Station(""), "stations.yaml", "/srv/bridge").stations[0].tracking.IsNull());
  const std::string error = ErrorOf(Station("    tracking: fast\n"));
  EXPECT_NE(error.find("station 'table-1': tracking must be a mapping of keys to values, got 'fast'"),
            std::string::npos)
      << error;
}

TEST(BridgeConfig, LoadReadsAFileAndResolvesAgainstItsFolder) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string folder = std::string(tmp != nullptr ? tmp : "/tmp");
  const std::string path = folder + "/bridge_config_test.yaml";
  std::ofstream(path) << kTwoStations;
  const BridgeConfig config = LoadBridgeConfig(path);
  EXPECT_EQ(config.path, path);
  EXPECT_EQ(config.stations[0].tags_path, std::filesystem::path(folder) / "tags.yaml");
  try {
    LoadBridgeConfig(folder + "/no_such_bridge.yaml");
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("no_such_bridge.yaml"), std::string::npos) << error.what();
  }
}

TEST(BridgeConfig, AMeasuredSceneGivesTheMirrorItsObstaclesAndMustFitTheRoom) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string folder = std::string(tmp != nullptr ? tmp : "/tmp");
  sim::RoomLayout measured = sim::testing::EmptyRoom({0, 0, 0}, {}, {sim::testing::Column(0.2, 0.1)});
  sim::ExplicitScene scene{measured.room_length_m, measured.room_width_m, measured.obstacles, measured.robot_start, {}};
  std::ofstream(folder + "/measured_table.json") << sim::ExplicitSceneToJson(scene);
  const BridgeConfig config = ParseBridgeConfig(Station("    scene: measured_table.json\n"), "stations.yaml", folder);
  EXPECT_EQ(config.stations[0].scene_path, std::filesystem::path(folder) / "measured_table.json");
  ASSERT_EQ(config.stations[0].measured_obstacles.size(), measured.obstacles.size());
  EXPECT_DOUBLE_EQ(config.stations[0].measured_obstacles.back().pose.x_m, measured.obstacles.back().pose.x_m);
  EXPECT_DOUBLE_EQ(config.stations[0].measured_obstacles.back().length_m, measured.obstacles.back().length_m);
  EXPECT_TRUE(ParseBridgeConfig(Station(""), "stations.yaml", folder).stations[0].scene_path.empty());

  const std::string other_room = ErrorOf(Station("    scene: " + folder + "/measured_table.json\n", "LargeColumns"));
  EXPECT_NE(other_room.find("scene: the measured room is 1 x 0.5 m, but room LargeColumns is"), std::string::npos)
      << other_room;
  const std::string missing = ErrorOf(Station("    scene: " + folder + "/no_such_scene.json\n"));
  EXPECT_NE(missing.find("scene: explicit scene: cannot read"), std::string::npos) << missing;
}

TEST(BridgeConfig, MistakesNameTheFileTheStationAndTheKey) {
  const std::string unknown = ErrorOf(Station("    timeing: {pose_timeout_s: 1}\n"));
  EXPECT_NE(unknown.find("'stations.yaml'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("station 'table-1'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("'timeing'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("did you mean 'timing'"), std::string::npos) << unknown;

  const std::string room = ErrorOf(Station("", "SmallEmty"));
  EXPECT_NE(room.find("room must be one of SmallEmpty, "), std::string::npos) << room;
  EXPECT_NE(room.find("got 'SmallEmty'"), std::string::npos) << room;
  EXPECT_NE(room.find("did you mean 'SmallEmpty'"), std::string::npos) << room;

  const std::string timing = ErrorOf(Station("    timing: {pose_timeout_s: -1}\n"));
  EXPECT_EQ(timing,
            "bridge config 'stations.yaml': station 'table-1': timing.pose_timeout_s must be a number in (0, 1e+06], "
            "got '-1'");

  const std::string timing_key = ErrorOf(Station("    timing: {pose_timeout: 1}\n"));
  EXPECT_NE(timing_key.find("station 'table-1': timing: unknown key 'pose_timeout' (did you mean 'pose_timeout_s'?)"),
            std::string::npos)
      << timing_key;

  const std::string missing = ErrorOf(
      "stations:\n  - name: table-1\n    room: SmallEmpty\n    tags: t.yaml\n"
      "    robot: {driver: simulated}\n");
  EXPECT_NE(missing.find("station 'table-1': missing required key 'camera'"), std::string::npos) << missing;

  const std::string camera = ErrorOf(
      "stations:\n  - name: table-1\n    room: SmallEmpty\n    camera: \"0\"\n"
      "    tags: t.yaml\n    robot: {driver: simulated}\n");
  EXPECT_NE(camera.find("station 'table-1': camera must be a mapping of keys to values, got '0'"), std::string::npos)
      << camera;

  const std::string twice = ErrorOf(Station("") +
                                    "  - name: table-1\n    room: SmallEmpty\n    camera: {source: "
                                    "\"1\"}\n    tags: t.yaml\n    robot: {driver: simulated}\n");
  EXPECT_NE(twice.find("'table-1' is used twice"), std::string::npos) << twice;

  const std::string unnamed = ErrorOf("stations:\n  - room: SmallEmpty\n");
  EXPECT_NE(unnamed.find("station #1: missing required key 'name'"), std::string::npos) << unnamed;

  EXPECT_NE(ErrorOf("stations: []\n").find("at least one station"), std::string::npos);
  EXPECT_NE(ErrorOf("station: []\n").find("did you mean 'stations'"), std::string::npos);
  const std::string yaml = ErrorOf("stations:\n  - name: [unclosed\n");
  EXPECT_NE(yaml.find("not valid YAML at line"), std::string::npos) << yaml;
}

}  // namespace
}  // namespace sam::bridge
