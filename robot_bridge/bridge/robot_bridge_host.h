// What sam_robot_bridge's main() does, given how to make a station: the bridge
// flags (--config, --fake-world, --real-time) on top of the server flags every host shares
// (service/host_main.h; --port defaults to 50052), the station pool, and serving until
// SIGINT/SIGTERM, which stop every robot.
#pragma once

#include <functional>
#include <memory>

#include "robot_bridge/bridge/clock.h"
#include "robot_bridge/bridge/station.h"
#include "robot_bridge/config/bridge_config.h"

namespace sam::bridge {

struct StationRunOptions {
  bool fake_world = false;  // the "real world" is a second simulation seen by a synthetic camera
  bool real_time = false;   // the fake world on the system clock instead of a simulated one
};

struct StationAssembly {
  // Makes one station (its hardware, tracker and episode logic), on `clock`;
  // throws ConfigError, or its part's own error, naming what it cannot open.
  std::function<std::unique_ptr<Station>(const StationConfig& station, const StationRunOptions& options, Clock& clock)>
      make_station;
  // The stations --fake-world serves when no --config is given.
  std::function<BridgeConfig()> fake_world_config;
};

// The stations' parts this binary was built with (vision, robots, fake world); defined by the
// library that links them, so sam_robot_bridge's main is one call.
StationAssembly BuiltInStationAssembly();

// Parses the flags, loads the config, makes every station and serves until SIGINT/SIGTERM.
// Returns the exit code: 0 after a clean shutdown, 2 for bad flags or a bad config, 1 when
// the server or a station cannot start (logged).
int RunRobotBridge(int argc, char** argv, const StationAssembly& assembly);

}  // namespace sam::bridge
