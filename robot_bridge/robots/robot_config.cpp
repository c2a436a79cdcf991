#include "robot_bridge/robots/robot_config.h"

#include <cstdlib>
#include <map>
#include <optional>
#include <vector>

#include "robot_bridge/config/config_error.h"
#include "server/sim/config.h"
#include "server/sim/constants.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

namespace {

// The Vector's own firmware clamps wheel speeds to 220 mm/s (the SDK's drive_wheels says so).
constexpr double kVectorTopWheelSpeed_m_per_s = 0.22;
// About the distance between the Vector's tread centres; a closed loop on tracked poses does not
// need it exactly, only to turn a turn rate into roughly the right wheel speeds.
constexpr double kVectorTrackWidth_m = 0.048;

enum class Applies { kBoth, kVector, kSimulated };

const std::map<std::string, Applies>& Keys() {
  static const std::map<std::string, Applies> keys = {
      {"driver", Applies::kBoth},
      {"name", Applies::kBoth},
      {"sdk_config", Applies::kVector},
      {"port", Applies::kVector},
      {"connect_timeout_s", Applies::kVector},
      {"control_grant_timeout_s", Applies::kVector},
      {"drive_failure_tolerance_s", Applies::kVector},
      {"max_wheel_speed_m_per_s", Applies::kBoth},
      {"max_turn_rate_rad_per_s", Applies::kBoth},
      {"max_wheel_acceleration_m_per_s2", Applies::kBoth},
      {"track_width_m", Applies::kBoth},
      {"command_latency_s", Applies::kSimulated},
      {"wheel_speed_noise_m_per_s", Applies::kSimulated},
      {"seed", Applies::kSimulated},
  };
  return keys;
}

std::vector<std::string> KeyNames() {
  std::vector<std::string> names;
  for (const auto& [name, applies] : Keys()) names.push_back(name);
  return names;
}

std::string ScalarText(const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar())
    throw ConfigError("robot." + key + " must be a single value, got a " +
                      (node.IsMap()        ? "mapping"
                       : node.IsSequence() ? "list"
                                           : "null"));
  return node.Scalar();
}

// A number within [low, high] (or (low, high] when `low_open`).
std::optional<double> Number(const YAML::Node& robot, const std::string& key, double low, double high, bool low_open) {
  const YAML::Node node = robot[key];
  if (!node) return std::nullopt;
  const std::string text = ScalarText(node, key);
  const std::optional<double> value = sim::ParseFiniteText(text);
  const bool in_range = value && (low_open ? *value > low : *value >= low) && *value <= high;
  if (!in_range) {
    throw ConfigError("robot." + key + " must be a number in " + (low_open ? "(" : "[") + sim::FormatDoubleText(low) +
                      ", " + sim::FormatDoubleText(high) + "], got '" + sim::ExcerptForMessage(text) + "'");
  }
  return value;
}

std::filesystem::path ResolvePath(const std::string& text, const std::filesystem::path& base_dir) {
  std::filesystem::path path = text;
  if (text == "~" || text.starts_with("~/")) {
    const char* home = std::getenv("HOME");
    if (home == nullptr) throw ConfigError("robot.sdk_config '" + text + "' starts with ~ but HOME is not set");
    path = std::filesystem::path(home) / (text.size() > 2 ? text.substr(2) : "");
  }
  if (path.is_relative()) path = base_dir / path;
  return path.lexically_normal();
}

}  // namespace

std::string_view RobotDriverKindName(RobotDriverKind kind) {
  return kind == RobotDriverKind::kVector ? "vector" : "simulated";
}

RobotConfig ParseRobotConfig(const YAML::Node& robot, const std::filesystem::path& base_dir) {
  if (!robot || !robot.IsMap()) {
    throw ConfigError("robot must be a mapping with at least 'driver: vector' or 'driver: simulated'");
  }
  RobotConfig config;
  const YAML::Node driver = robot["driver"];
  if (!driver) throw ConfigError("robot.driver is missing; allowed: vector, simulated");
  const std::string driver_text = ScalarText(driver, "driver");
  if (driver_text == "vector") {
    config.driver = RobotDriverKind::kVector;
  } else if (driver_text == "simulated") {
    config.driver = RobotDriverKind::kSimulated;
  } else {
    throw ConfigError("robot.driver '" + sim::ExcerptForMessage(driver_text) +
                      "' is not a driver; allowed: vector, simulated" +
                      sim::DidYouMean(driver_text, {"vector", "simulated"}));
  }
  const bool vector = config.driver == RobotDriverKind::kVector;

  for (const auto& entry : robot) {
    const std::string key = entry.first.Scalar();
    const auto found = Keys().find(key);
    if (found == Keys().end()) {
      throw ConfigError("robot." + sim::ExcerptForMessage(key) + " is not a robot key" +
                        sim::DidYouMean(key, KeyNames()) + "; allowed: " + sim::JoinNames(KeyNames()));
    }
    if ((found->second == Applies::kVector && !vector) || (found->second == Applies::kSimulated && vector)) {
      throw ConfigError("robot." + key +
                        " applies only to driver: " + (found->second == Applies::kVector ? "vector" : "simulated") +
                        ", this robot's driver is " + driver_text);
    }
  }

  if (const YAML::Node name = robot["name"]) config.name = ScalarText(name, "name");
  if (vector && config.name.empty()) {
    throw ConfigError(
        "robot.name is required for driver: vector: the robot's name as in sdk_config.ini, e.g. Vector-A1B2");
  }
  if (config.name.empty()) config.name = "simulated";

  config.limits.track_width_m = vector ? kVectorTrackWidth_m : 2 * sim::kRobotHalfWidth_m;
  const double top_speed_m_per_s = vector ? kVectorTopWheelSpeed_m_per_s : 1.0;
  if (auto v = Number(robot, "max_wheel_speed_m_per_s", 0.0, top_speed_m_per_s, true))
    config.limits.max_wheel_speed_m_per_s = *v;
  if (auto v = Number(robot, "max_turn_rate_rad_per_s", 0.0, 20.0, true)) config.limits.max_turn_rate_rad_per_s = *v;
  if (auto v = Number(robot, "max_wheel_acceleration_m_per_s2", 0.0, 10.0, true)) {
    config.limits.max_wheel_acceleration_m_per_s2 = *v;
  }
  if (auto v = Number(robot, "track_width_m", 0.0, 1.0, true)) config.limits.track_width_m = *v;

  if (vector) {
    const YAML::Node sdk_config = robot["sdk_config"];
    config.sdk_config_path =
        ResolvePath(sdk_config ? ScalarText(sdk_config, "sdk_config") : "~/.anki_vector/sdk_config.ini", base_dir);
    if (const YAML::Node port = robot["port"]) {
      const std::string text = ScalarText(port, "port");
      const std::optional<int> value = sim::ParseIntegerText<int>(text);
      if (!value || *value < 1 || *value > 65535)
        throw ConfigError("robot.port must be an integer in [1, 65535], got '" + sim::ExcerptForMessage(text) + "'");
      config.port = *value;
    }
    if (auto v = Number(robot, "connect_timeout_s", 0.0, 600.0, true)) config.connect_timeout_s = *v;
    if (auto v = Number(robot, "control_grant_timeout_s", 0.0, 600.0, true)) config.control_grant_timeout_s = *v;
    if (auto v = Number(robot, "drive_failure_tolerance_s", 0.0, 10.0, false)) config.drive_failure_tolerance_s = *v;
  } else {
    if (auto v = Number(robot, "command_latency_s", 0.0, 1.0, false)) config.simulated.command_latency_s = *v;
    if (auto v = Number(robot, "wheel_speed_noise_m_per_s", 0.0, 0.1, false))
      config.simulated.wheel_speed_noise_m_per_s = *v;
    if (const YAML::Node seed = robot["seed"]) {
      const std::string text = ScalarText(seed, "seed");
      const std::optional<std::uint64_t> value = sim::ParseIntegerText<std::uint64_t>(text);
      if (!value)
        throw ConfigError("robot.seed must be an integer in [0, 2^64), got '" + sim::ExcerptForMessage(text) + "'");
      config.simulated.seed = *value;
    }
  }
  return config;
}

}  // namespace sam::bridge
