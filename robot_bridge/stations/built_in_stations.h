// The stations sam_robot_bridge is built with: a real station (camera, calibration, tag layout,
// tracking section, Vector driver) or, with --fake-world, a fake world of the station's room, both
// run by a TrackedStation; and the station --fake-world serves when no --config is given.
#pragma once

#include <memory>

#include "robot_bridge/bridge/clock.h"
#include "robot_bridge/bridge/robot_bridge_host.h"
#include "robot_bridge/config/bridge_config.h"
#include "robot_bridge/fake_world/fake_world.h"
#include "robot_bridge/stations/tracked_station.h"

namespace sam::bridge {

// Frames per second of the fake world's camera (of its clock's time): one control tick each.
inline constexpr double kFakeWorldFramesPerSecond = 5.0;

// Throws ConfigError naming the station and what it cannot open or use (a camera, a file,
// a robot that does not answer, a simulated robot without --fake-world).
std::unique_ptr<TrackedStation> MakeTrackedStation(const StationConfig& station, const StationRunOptions& options,
                                                   Clock& clock);

// The parts of a fake-world station of `station`'s room, for tests that tune them before
// building the station: its FakeWorld is parts.hardware.
TrackedStationParts FakeWorldStationParts(const StationConfig& station, const FakeWorldOptions& options, Clock& clock);

// One station, "fake-table", in room SmallEmpty with a simulated robot.
BridgeConfig FakeWorldBridgeConfig();

}  // namespace sam::bridge
