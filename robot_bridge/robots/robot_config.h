// The `robot:` section of a bridge station: which driver, its name, its limits and its options.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "robot_bridge/robots/robot_limits.h"

namespace sam::bridge {

enum class RobotDriverKind { kVector, kSimulated };
std::string_view RobotDriverKindName(RobotDriverKind kind);  // "vector", "simulated"

// How the simulated robot departs from its commands.
struct SimulatedRobotOptions {
  double command_latency_s = 0.05;           // a command takes effect this long after it is sent
  double wheel_speed_noise_m_per_s = 0.002;  // standard deviation, each wheel, redrawn every 10 ms
  std::uint64_t seed = 0;
};

struct RobotConfig {
  RobotDriverKind driver = RobotDriverKind::kSimulated;
  std::string name;                        // the Vector's name ("Vector-A1B2"): its sdk_config entry and TLS name
  std::filesystem::path sdk_config_path;   // Vector only; absolute
  int port = 443;                          // Vector only: the robot's gateway port
  double connect_timeout_s = 10.0;         // Vector only: the connection and the first call (slow after a boot)
  double control_grant_timeout_s = 10.0;   // Vector only: how long to wait for behavior control
  double drive_failure_tolerance_s = 1.0;  // Vector only: how long failed wheel commands in a row are skipped
  RobotLimits limits;
  SimulatedRobotOptions simulated;  // simulated only
};

// Parses the `robot:` mapping. Keys: driver (vector | simulated, required), name (required for
// vector), sdk_config (vector; default ~/.anki_vector/sdk_config.ini; "~" is $HOME, a relative
// path is relative to `base_dir`), max_wheel_speed_m_per_s, max_turn_rate_rad_per_s,
// max_wheel_acceleration_m_per_s2, track_width_m, port, connect_timeout_s, control_grant_timeout_s,
// drive_failure_tolerance_s (vector), command_latency_s, wheel_speed_noise_m_per_s, seed (simulated). Throws
// ConfigError naming the key ("robot.max_wheel_speed_m_per_s"), the value and what is allowed.
RobotConfig ParseRobotConfig(const YAML::Node& robot, const std::filesystem::path& base_dir);

}  // namespace sam::bridge
