// The bridge's one YAML reader: typed reads with their defaults, and every mistake refused with a
// ConfigError naming the key (with its file and path), the value and what is allowed.
#include "robot_bridge/config/yaml_fields.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <type_traits>

#include "robot_bridge/config/config_error.h"

namespace sam::bridge {
namespace {

static_assert(std::is_base_of_v<sim::ConfigError, ConfigError>);
static_assert(std::is_base_of_v<std::invalid_argument, ConfigError>);

// The message of the ConfigError that `read` throws ("no error" when it does not).
std::string ErrorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "no error";
}

YamlFields Robot(const std::string& yaml) { return YamlFields(YAML::Load(yaml), "robot"); }

TEST(YamlFieldsTest, KeysAreNamedByTheirPathAndTheFileOrSectionTheyAreIn) {
  const YamlFields robot = Robot("{port: 1}");
  EXPECT_EQ(robot.where(), "robot");
  EXPECT_EQ(robot.KeyName("port"), "robot.port");

  const YAML::Node station = YAML::Load("{timing: {pose_timeout_s: 1}}");
  const YamlFields top(station, "bridge config 'b.yaml': station 'table-1'", "");
  EXPECT_EQ(top.where(), "bridge config 'b.yaml': station 'table-1'");
  EXPECT_EQ(top.KeyName("room"), "bridge config 'b.yaml': station 'table-1': room");
  const YamlFields timing = top.RequiredMap("timing");
  EXPECT_EQ(timing.where(), "bridge config 'b.yaml': station 'table-1': timing");
  EXPECT_EQ(timing.KeyName("pose_timeout_s"), "bridge config 'b.yaml': station 'table-1': timing.pose_timeout_s");
  EXPECT_EQ(ErrorOf([&] { timing.Fail("pose_timeout_s", "must be shorter than action_timeout_s"); }),
            "bridge config 'b.yaml': station 'table-1': timing.pose_timeout_s must be shorter than action_timeout_s");
}

TEST(YamlFieldsTest, OptionalReadsGiveNothingForAMissingKey) {
  const YamlFields empty = Robot("{}");
  EXPECT_FALSE(empty.OptionalString("name").has_value());
  EXPECT_FALSE(empty.OptionalInt("port").has_value());
  EXPECT_FALSE(empty.OptionalIntIn("port", 1, 65535).has_value());
  EXPECT_FALSE(empty.OptionalUInt64("seed").has_value());
  EXPECT_FALSE(empty.OptionalDoubleIn("speed", {0.0, 1.0, true}).has_value());
  EXPECT_FALSE(empty.OptionalMap("timing").has_value());
  EXPECT_DOUBLE_EQ(empty.OptionalDouble("speed", 0.25), 0.25);
}

TEST(YamlFieldsTest, TypedReadsOfPresentKeys) {
  const YamlFields robot = Robot(
      "{driver: vector, name: V, port: 8443, retries: 10.0, seed: 18446744073709551615, speed: 0.2, latency: 0,"
      " ids: [3, 1], timing: {pose_timeout_s: 0.5}, stations: []}");
  EXPECT_EQ(robot.RequiredChoice("driver", {"vector", "simulated"}), "vector");
  EXPECT_EQ(robot.OptionalString("name"), "V");
  EXPECT_EQ(robot.OptionalIntIn("port", 1, 65535), 8443);
  EXPECT_EQ(robot.OptionalInt("retries"), 10);  // an integral float, as YAML writers produce
  EXPECT_EQ(robot.OptionalUInt64("seed"), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(robot.OptionalDoubleIn("speed", {0.0, 0.22, true}), 0.2);
  EXPECT_EQ(robot.OptionalDoubleIn("latency", {0.0, 1.0}), 0.0);  // [0, 1] holds its low end
  EXPECT_EQ(robot.RequiredIntList("ids"), (std::vector<int>{3, 1}));
  EXPECT_DOUBLE_EQ(robot.RequiredMap("timing").RequiredDouble("pose_timeout_s", 0.0), 0.5);
  EXPECT_EQ(robot.RequiredList("stations").size(), 0u);
  robot.RejectUnknownKeys(
      {"driver", "name", "port", "retries", "seed", "speed", "latency", "ids", "timing", "stations", "unused"});
}

TEST(YamlFieldsTest, ErrorsNameTheKeyTheValueAndWhatIsAllowed) {
  EXPECT_EQ(ErrorOf([] { Robot("[1, 2]"); }), "robot must be a mapping of keys to values, got a list");
  EXPECT_EQ(ErrorOf([] {
              Robot("{drivr: vector}").RejectUnknownKeys({"driver", "name"});
            }),
            "robot: unknown key 'drivr' (did you mean 'driver'?); allowed keys: driver, name");
  EXPECT_EQ(ErrorOf([] {
              Robot("{}").RequiredChoice("driver", {"vector", "simulated"});
            }),
            "robot: missing required key 'driver'; allowed: vector, simulated");
  EXPECT_EQ(ErrorOf([] {
              Robot("{driver: vectr}").RequiredChoice("driver", {"vector", "simulated"});
            }),
            "robot.driver must be one of vector, simulated, got 'vectr' (did you mean 'vector'?)");
  EXPECT_EQ(ErrorOf([] { Robot("{}").RequiredString("name"); }), "robot: missing required key 'name'");
  EXPECT_EQ(ErrorOf([] { Robot("{name: ''}").OptionalString("name"); }), "robot.name must not be empty");
  EXPECT_EQ(ErrorOf([] { Robot("{name: [a, b]}").OptionalString("name"); }),
            "robot.name must be a single value, got a list");
  EXPECT_EQ(ErrorOf([] { Robot("{name: {a: b}}").OptionalString("name"); }),
            "robot.name must be a single value, got a mapping");
  EXPECT_EQ(ErrorOf([] { Robot("{name: ~}").OptionalString("name"); }), "robot.name must be a single value, got null");
  EXPECT_EQ(ErrorOf([] { Robot("{port: many}").OptionalInt("port"); }), "robot.port must be an integer, got 'many'");
  EXPECT_EQ(ErrorOf([] { Robot("{port: 70000}").OptionalIntIn("port", 1, 65535); }),
            "robot.port must be an integer in [1, 65535], got '70000'");
  EXPECT_EQ(ErrorOf([] { Robot("{port: 1.5}").OptionalIntIn("port", 1, 65535); }),
            "robot.port must be an integer in [1, 65535], got '1.5'");
  EXPECT_EQ(ErrorOf([] { Robot("{seed: -1}").OptionalUInt64("seed"); }),
            "robot.seed must be an integer in [0, 2^64), got '-1'");
  EXPECT_EQ(ErrorOf([] { Robot("{seed: 18446744073709551616}").OptionalUInt64("seed"); }),
            "robot.seed must be an integer in [0, 2^64), got '18446744073709551616'");
  EXPECT_EQ(ErrorOf([] {
              Robot("{speed: 0}").OptionalDoubleIn("speed", {0.0, 0.22, true});
            }),
            "robot.speed must be a number in (0, 0.22], got '0'");
  EXPECT_EQ(ErrorOf([] {
              Robot("{speed: 0.3}").OptionalDoubleIn("speed", {0.0, 0.22, true});
            }),
            "robot.speed must be a number in (0, 0.22], got '0.3'");
  EXPECT_EQ(ErrorOf([] {
              Robot("{latency: -1}").OptionalDoubleIn("latency", {0.0, 1.0});
            }),
            "robot.latency must be a number in [0, 1], got '-1'");
  EXPECT_EQ(ErrorOf([] {
              Robot("{latency: .nan}").OptionalDoubleIn("latency", {0.0, 1.0});
            }),
            "robot.latency must be a number in [0, 1], got '.nan'");
  EXPECT_EQ(ErrorOf([] { Robot("{size: fast}").RequiredDouble("size"); }),
            "robot.size must be a finite number, got 'fast'");
  EXPECT_EQ(ErrorOf([] { Robot("{size: 0}").RequiredDouble("size", 0.0); }),
            "robot.size must be greater than 0, got 0");
  EXPECT_EQ(ErrorOf([] { Robot("{ids: 3}").RequiredIntList("ids"); }), "robot.ids must be a list of integers, got '3'");
  EXPECT_EQ(ErrorOf([] { Robot("{ids: [1, x]}").RequiredIntList("ids"); }), "robot.ids[1] must be an integer, got 'x'");
  EXPECT_EQ(ErrorOf([] { Robot("{stations: x}").RequiredList("stations"); }), "robot.stations must be a list, got 'x'");
  EXPECT_EQ(ErrorOf([] { Robot("{}").RequiredMap("timing"); }), "robot: missing required key 'timing'");
  EXPECT_EQ(ErrorOf([] { Robot("{timing: fast}").OptionalMap("timing"); }),
            "robot.timing must be a mapping of keys to values, got 'fast'");
}

TEST(YamlFieldsTest, AValueQuotedInAMessageIsCutShort) {
  const std::string long_name(300, 'x');
  const std::string error = ErrorOf([&] { Robot("{port: " + long_name + "}").OptionalInt("port"); });
  EXPECT_NE(error.find("... (300 bytes in all)"), std::string::npos) << error;
  EXPECT_LT(error.size(), 280u) << error;
}

}  // namespace
}  // namespace sam::bridge
