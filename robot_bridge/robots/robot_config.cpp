#include "robot_bridge/robots/robot_config.h"

#include <cstdlib>
#include <map>
#include <vector>

#include "robot_bridge/config/config_error.h"
#include "robot_bridge/config/yaml_fields.h"
#include "server/sim/constants.h"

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
  const YamlFields fields(robot, "robot");
  fields.RejectUnknownKeys(KeyNames());
  RobotConfig config;
  const std::string driver = fields.RequiredChoice("driver", {"vector", "simulated"});
  config.driver = driver == "vector" ? RobotDriverKind::kVector : RobotDriverKind::kSimulated;
  const bool vector = config.driver == RobotDriverKind::kVector;
  for (const auto& [key, applies] : Keys()) {
    if (fields.Has(key) && ((applies == Applies::kVector && !vector) || (applies == Applies::kSimulated && vector))) {
      fields.Fail(key, std::string("applies only to driver: ") +
                           (applies == Applies::kVector ? "vector" : "simulated") + ", this robot's driver is " +
                           driver);
    }
  }

  config.name = fields.OptionalString("name").value_or("");
  if (vector && config.name.empty()) {
    fields.Fail("name", "is required for driver: vector: the robot's name as in sdk_config.ini, e.g. Vector-A1B2");
  }
  if (config.name.empty()) config.name = "simulated";

  config.limits.track_width_m = vector ? kVectorTrackWidth_m : 2 * sim::kRobotHalfWidth_m;
  const double top_speed_m_per_s = vector ? kVectorTopWheelSpeed_m_per_s : 1.0;
  RobotLimits& limits = config.limits;
  limits.max_wheel_speed_m_per_s = fields.OptionalDoubleIn("max_wheel_speed_m_per_s", {0.0, top_speed_m_per_s, true})
                                       .value_or(limits.max_wheel_speed_m_per_s);
  limits.max_turn_rate_rad_per_s =
      fields.OptionalDoubleIn("max_turn_rate_rad_per_s", {0.0, 20.0, true}).value_or(limits.max_turn_rate_rad_per_s);
  limits.max_wheel_acceleration_m_per_s2 = fields.OptionalDoubleIn("max_wheel_acceleration_m_per_s2", {0.0, 10.0, true})
                                               .value_or(limits.max_wheel_acceleration_m_per_s2);
  limits.track_width_m = fields.OptionalDoubleIn("track_width_m", {0.0, 1.0, true}).value_or(limits.track_width_m);

  if (vector) {
    config.sdk_config_path =
        ResolvePath(fields.OptionalString("sdk_config").value_or("~/.anki_vector/sdk_config.ini"), base_dir);
    config.port = fields.OptionalIntIn("port", 1, 65535).value_or(config.port);
    config.connect_timeout_s =
        fields.OptionalDoubleIn("connect_timeout_s", {0.0, 600.0, true}).value_or(config.connect_timeout_s);
    config.control_grant_timeout_s =
        fields.OptionalDoubleIn("control_grant_timeout_s", {0.0, 600.0, true}).value_or(config.control_grant_timeout_s);
    config.drive_failure_tolerance_s =
        fields.OptionalDoubleIn("drive_failure_tolerance_s", {0.0, 10.0}).value_or(config.drive_failure_tolerance_s);
  } else {
    SimulatedRobotOptions& simulated = config.simulated;
    simulated.command_latency_s =
        fields.OptionalDoubleIn("command_latency_s", {0.0, 1.0}).value_or(simulated.command_latency_s);
    simulated.wheel_speed_noise_m_per_s =
        fields.OptionalDoubleIn("wheel_speed_noise_m_per_s", {0.0, 0.1}).value_or(simulated.wheel_speed_noise_m_per_s);
    simulated.seed = fields.OptionalUInt64("seed").value_or(simulated.seed);
  }
  return config;
}

}  // namespace sam::bridge
