// The one reader of the bridge's YAML configs (the bridge file and its stations, camera, tag
// layout, tracking and robot sections): typed reads of mapping entries whose errors say where the
// entry is ("tags.yaml: corners[2].size_m", "robot.port") with the value and what is allowed, and a
// check that a mapping has no keys other than the known ones. Every error is a ConfigError.
// Scalars are read by the parsers every config reader shares (server/sim/text_values.h).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sam::bridge {

// An interval of numbers: [low, high], or (low, high] when `low_open`.
struct NumberRange {
  double low = 0.0;
  double high = 0.0;
  bool low_open = false;

  bool Contains(double value) const;
  std::string Text() const;  // "(0, 0.22]"
};

// A YAML value as a message quotes it: its text ("'0.3'"), "a mapping", "a list" or "null".
std::string DescribeYamlValue(const YAML::Node& node);

class YamlFields {
 public:
  // `where` names the mapping in messages and a key is "<where>.<key>": "robot" gives
  // "robot.port". Throws ConfigError unless `node` is a mapping.
  YamlFields(const YAML::Node& node, std::string where);
  // `context` names the file or section apart from the key path `path` of the mapping in it ("" at
  // its top): a key is "<context>: <path>.<key>", e.g. "tags.yaml: corners[2].size_m" or
  // "bridge config 'b.yaml': station 'table-1': timing.pose_timeout_s".
  YamlFields(const YAML::Node& node, std::string context, std::string path);

  // Throws ConfigError naming the first key not in `known` (with "did you mean").
  void RejectUnknownKeys(const std::vector<std::string>& known) const;

  bool Has(const std::string& key) const;
  const YAML::Node& node() const { return node_; }
  // The mapping in messages: "robot", "tags.yaml: corners[2]", "bridge config 'b.yaml'".
  const std::string& where() const { return where_; }
  // A key in messages: "robot.port", "tags.yaml: corners[2].size_m".
  std::string KeyName(const std::string& key) const;
  // Throws ConfigError "<KeyName(key)> <problem>", for a check beyond the reads below.
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;

  // The mapping at `key`, its keys named by their path ("timing.pose_timeout_s").
  YamlFields RequiredMap(const std::string& key) const;
  std::optional<YamlFields> OptionalMap(const std::string& key) const;
  // The list at `key`, perhaps empty.
  YAML::Node RequiredList(const std::string& key) const;

  std::string RequiredString(const std::string& key) const;  // not empty
  std::optional<std::string> OptionalString(const std::string& key) const;
  // One of `allowed` (with "did you mean").
  std::string RequiredChoice(const std::string& key, const std::vector<std::string>& allowed) const;
  int RequiredInt(const std::string& key) const;
  std::optional<int> OptionalInt(const std::string& key) const;
  // An integer in [low, high].
  std::optional<int> OptionalIntIn(const std::string& key, int low, int high) const;
  // An integer in [0, 2^64).
  std::optional<std::uint64_t> OptionalUInt64(const std::string& key) const;
  // A finite number; `minimum_exclusive` refuses values <= it.
  double RequiredDouble(const std::string& key, std::optional<double> minimum_exclusive = std::nullopt) const;
  double OptionalDouble(const std::string& key, double fallback) const;
  // A finite number in `range`.
  std::optional<double> OptionalDoubleIn(const std::string& key, const NumberRange& range) const;
  std::vector<int> RequiredIntList(const std::string& key) const;

 private:
  [[noreturn]] void FailMissing(const std::string& key, const std::string& allowed = "") const;
  std::string KeyPath(const std::string& key) const;
  std::string Scalar(const std::string& key) const;

  YAML::Node node_;
  std::string context_;  // "" when the mapping is named by its path alone
  std::string path_;
  std::string where_;
};

}  // namespace sam::bridge
