#include "robot_bridge/config/yaml_fields.h"

#include <algorithm>

#include "robot_bridge/config/config_error.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

YamlFields::YamlFields(const YAML::Node& node, std::string where) : node_(node), where_(std::move(where)) {
  if (!node_.IsMap()) {
    throw ConfigError(where_ + " must be a mapping of keys to values");
  }
}

void YamlFields::RejectUnknownKeys(const std::vector<std::string>& known) const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      throw ConfigError(where_ + ": unknown key '" + sim::ExcerptForMessage(key) + "'" + sim::DidYouMean(key, known) +
                        "; allowed keys: " + sim::JoinNames(known));
    }
  }
}

bool YamlFields::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

std::string YamlFields::Scalar(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (!value) throw ConfigError(where_ + ": missing required key '" + key + "'");
  if (!value.IsScalar()) throw ConfigError(where_ + "." + key + " must be a single value");
  return value.Scalar();
}

std::string YamlFields::RequiredString(const std::string& key) const {
  const std::string text = Scalar(key);
  if (text.empty()) throw ConfigError(where_ + "." + key + " must not be empty");
  return text;
}

std::optional<std::string> YamlFields::OptionalString(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return RequiredString(key);
}

int YamlFields::RequiredInt(const std::string& key) const {
  const std::string text = Scalar(key);
  const std::optional<int> value = sim::ParseIntegerText<int>(text);
  if (!value) {
    throw ConfigError(where_ + "." + key + " must be an integer, got '" + sim::ExcerptForMessage(text) + "'");
  }
  return *value;
}

double YamlFields::RequiredDouble(const std::string& key, std::optional<double> minimum_exclusive) const {
  const std::string text = Scalar(key);
  const std::optional<double> value = sim::ParseFiniteText(text);
  if (!value) {
    throw ConfigError(where_ + "." + key + " must be a finite number, got '" + sim::ExcerptForMessage(text) + "'");
  }
  if (minimum_exclusive && *value <= *minimum_exclusive) {
    throw ConfigError(where_ + "." + key + " must be greater than " + sim::FormatDoubleText(*minimum_exclusive) +
                      ", got " + sim::FormatDoubleText(*value));
  }
  return *value;
}

double YamlFields::OptionalDouble(const std::string& key, double fallback) const {
  return Has(key) ? RequiredDouble(key) : fallback;
}

std::vector<int> YamlFields::RequiredIntList(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (!value) throw ConfigError(where_ + ": missing required key '" + key + "'");
  if (!value.IsSequence()) throw ConfigError(where_ + "." + key + " must be a list of integers");
  std::vector<int> list;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string text = value[i].IsScalar() ? value[i].Scalar() : std::string("<not a value>");
    const std::optional<int> item = sim::ParseIntegerText<int>(text);
    if (!item) {
      throw ConfigError(where_ + "." + key + "[" + std::to_string(i) + "] must be an integer, got '" +
                        sim::ExcerptForMessage(text) + "'");
    }
    list.push_back(*item);
  }
  return list;
}

}  // namespace sam::bridge
