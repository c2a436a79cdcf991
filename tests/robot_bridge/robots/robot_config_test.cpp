#include "robot_bridge/robots/robot_config.h"

#include <gtest/gtest.h>

#include "robot_bridge/config/config_error.h"

namespace sam::bridge {
namespace {

RobotConfig Parse(const std::string& yaml, const std::filesystem::path& base_dir = "/etc/sam") {
  return ParseRobotConfig(YAML::Load(yaml), base_dir);
}

std::string ErrorOf(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "no error";
}

TEST(RobotConfigTest, VectorWithEveryKey) {
  const RobotConfig config = Parse(
      "{driver: vector, name: Vector-A1B2, sdk_config: vector/sdk_config.ini, max_wheel_speed_m_per_s: 0.1,"
      " max_turn_rate_rad_per_s: 1.5, max_wheel_acceleration_m_per_s2: 0.4, track_width_m: 0.05,"
      " control_grant_timeout_s: 3}");
  EXPECT_EQ(config.driver, RobotDriverKind::kVector);
  EXPECT_EQ(config.name, "Vector-A1B2");
  EXPECT_EQ(config.sdk_config_path, std::filesystem::path("/etc/sam/vector/sdk_config.ini"));
  EXPECT_DOUBLE_EQ(config.limits.max_wheel_speed_m_per_s, 0.1);
  EXPECT_DOUBLE_EQ(config.limits.max_turn_rate_rad_per_s, 1.5);
  EXPECT_DOUBLE_EQ(config.limits.max_wheel_acceleration_m_per_s2, 0.4);
  EXPECT_DOUBLE_EQ(config.limits.track_width_m, 0.05);
  EXPECT_DOUBLE_EQ(config.control_grant_timeout_s, 3.0);
}

TEST(RobotConfigTest, VectorConnectionKeysAndTheirDefaults) {
  const RobotConfig defaults = Parse("{driver: vector, name: V}");
  EXPECT_EQ(defaults.port, 443);
  EXPECT_DOUBLE_EQ(defaults.connect_timeout_s, 10.0);
  EXPECT_DOUBLE_EQ(defaults.drive_failure_tolerance_s, 1.0);
  const RobotConfig config =
      Parse("{driver: vector, name: V, port: 8443, connect_timeout_s: 30, drive_failure_tolerance_s: 0}");
  EXPECT_EQ(config.port, 8443);
  EXPECT_DOUBLE_EQ(config.connect_timeout_s, 30.0);
  EXPECT_DOUBLE_EQ(config.drive_failure_tolerance_s, 0.0);
  EXPECT_EQ(ErrorOf("{driver: vector, name: V, port: 70000}"),
            "robot.port must be an integer in [1, 65535], got '70000'");
  EXPECT_EQ(ErrorOf("{driver: vector, name: V, connect_timeout_s: 0}"),
            "robot.connect_timeout_s must be a number in (0, 600], got '0'");
  EXPECT_EQ(ErrorOf("{driver: vector, name: V, drive_failure_tolerance_s: 11}"),
            "robot.drive_failure_tolerance_s must be a number in [0, 10], got '11'");
  EXPECT_EQ(ErrorOf("{driver: simulated, port: 443}"),
            "robot.port applies only to driver: vector, this robot's driver is simulated");
}

TEST(RobotConfigTest, VectorSdkConfigDefaultsToTheSdksOwnFileUnderHome) {
  setenv("HOME", "/home/someone", 1);
  const RobotConfig config = Parse("{driver: vector, name: Vector-A1B2}");
  EXPECT_EQ(config.sdk_config_path, std::filesystem::path("/home/someone/.anki_vector/sdk_config.ini"));
  EXPECT_EQ(Parse("{driver: vector, name: V, sdk_config: /abs/x.ini}").sdk_config_path,
            std::filesystem::path("/abs/x.ini"));
}

TEST(RobotConfigTest, SimulatedDefaultsAndOptions) {
  const RobotConfig defaults = Parse("{driver: simulated}");
  EXPECT_EQ(defaults.driver, RobotDriverKind::kSimulated);
  EXPECT_EQ(defaults.name, "simulated");
  EXPECT_DOUBLE_EQ(defaults.limits.track_width_m, 0.06);  // the simulated robot's width
  EXPECT_DOUBLE_EQ(defaults.limits.max_wheel_speed_m_per_s, 0.15);

  const RobotConfig config =
      Parse("{driver: simulated, name: sim-1, command_latency_s: 0, wheel_speed_noise_m_per_s: 0.01, seed: 7}");
  EXPECT_EQ(config.name, "sim-1");
  EXPECT_DOUBLE_EQ(config.simulated.command_latency_s, 0.0);
  EXPECT_DOUBLE_EQ(config.simulated.wheel_speed_noise_m_per_s, 0.01);
  EXPECT_EQ(config.simulated.seed, 7u);
}

TEST(RobotConfigTest, ErrorsNameTheKeyTheValueAndWhatIsAllowed) {
  EXPECT_EQ(ErrorOf("{}"), "robot: missing required key 'driver'; allowed: vector, simulated");
  EXPECT_EQ(ErrorOf("{driver: vectr}"),
            "robot.driver must be one of vector, simulated, got 'vectr' (did you mean 'vector'?)");
  EXPECT_NE(ErrorOf("{driver: vector}").find("robot.name is required"), std::string::npos);
  EXPECT_EQ(ErrorOf("{driver: vector, name: V, max_wheel_speed_m_per_s: 0.3}"),
            "robot.max_wheel_speed_m_per_s must be a number in (0, 0.22], got '0.3'");
  EXPECT_EQ(ErrorOf("{driver: simulated, max_turn_rate_rad_per_s: fast}"),
            "robot.max_turn_rate_rad_per_s must be a number in (0, 20], got 'fast'");
  EXPECT_EQ(ErrorOf("{driver: simulated, command_latency_s: -1}"),
            "robot.command_latency_s must be a number in [0, 1], got '-1'");
  EXPECT_EQ(ErrorOf("{driver: simulated, seed: 1.5}"), "robot.seed must be an integer in [0, 2^64), got '1.5'");
  EXPECT_NE(ErrorOf("{driver: simulated, max_wheel_sped_m_per_s: 0.1}")
                .find("robot: unknown key 'max_wheel_sped_m_per_s' (did you mean 'max_wheel_speed_m_per_s'?)"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("{driver: simulated, sdk_config: x.ini}"),
            "robot.sdk_config applies only to driver: vector, this robot's driver is simulated");
  EXPECT_EQ(ErrorOf("{driver: vector, name: V, seed: 1}"),
            "robot.seed applies only to driver: simulated, this robot's driver is vector");
  EXPECT_EQ(ErrorOf("{driver: simulated, name: [a, b]}"), "robot.name must be a single value, got a list");
  EXPECT_EQ(ErrorOf("[1]"), "robot must be a mapping with at least 'driver: vector' or 'driver: simulated'");
}

}  // namespace
}  // namespace sam::bridge
