// Typed reads of YAML mapping entries whose errors say where the entry is ("tags.yaml: corners[2].size_m")
// and what is allowed, and a check that a mapping has no keys other than the known ones.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

namespace sam::bridge {

// `where` names the mapping in messages, e.g. "tags.yaml: robot".
class YamlFields {
 public:
  YamlFields(const YAML::Node& node, std::string where);

  // Throws ConfigError naming the first key not in `known` (with "did you mean").
  void RejectUnknownKeys(const std::vector<std::string>& known) const;

  bool Has(const std::string& key) const;
  const YAML::Node& node() const { return node_; }
  const std::string& where() const { return where_; }

  std::string RequiredString(const std::string& key) const;
  std::optional<std::string> OptionalString(const std::string& key) const;
  int RequiredInt(const std::string& key) const;
  // A finite number; `minimum_exclusive` refuses values <= it.
  double RequiredDouble(const std::string& key, std::optional<double> minimum_exclusive = std::nullopt) const;
  double OptionalDouble(const std::string& key, double fallback) const;
  std::vector<int> RequiredIntList(const std::string& key) const;

 private:
  std::string Scalar(const std::string& key) const;

  YAML::Node node_;
  std::string where_;
};

}  // namespace sam::bridge
