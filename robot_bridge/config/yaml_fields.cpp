#include "robot_bridge/config/yaml_fields.h"

#include <algorithm>

#include "robot_bridge/config/config_error.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

bool NumberRange::Contains(double value) const { return (low_open ? value > low : value >= low) && value <= high; }

std::string NumberRange::Text() const {
  return std::string(low_open ? "(" : "[") + sim::FormatDoubleText(low) + ", " + sim::FormatDoubleText(high) + "]";
}

std::string DescribeYamlValue(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + sim::ExcerptForMessage(node.Scalar()) + "'";
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a list";
  return "null";
}

YamlFields::YamlFields(const YAML::Node& node, std::string where) : YamlFields(node, "", std::move(where)) {}

YamlFields::YamlFields(const YAML::Node& node, std::string context, std::string path)
    : node_(node),
      context_(std::move(context)),
      path_(std::move(path)),
      where_(context_.empty() ? path_
             : path_.empty()  ? context_
                              : context_ + ": " + path_) {
  if (!node_.IsMap()) {
    throw ConfigError(where_ + " must be a mapping of keys to values, got " + DescribeYamlValue(node_));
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

std::string YamlFields::KeyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

std::string YamlFields::KeyName(const std::string& key) const {
  return context_.empty() ? KeyPath(key) : context_ + ": " + KeyPath(key);
}

void YamlFields::Fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(KeyName(key) + " " + problem);
}

void YamlFields::FailMissing(const std::string& key, const std::string& allowed) const {
  throw ConfigError(where_ + ": missing required key '" + key + "'" + (allowed.empty() ? "" : "; allowed: " + allowed));
}

YamlFields YamlFields::RequiredMap(const std::string& key) const {
  if (!Has(key)) FailMissing(key);
  return YamlFields(node_[key], context_, KeyPath(key));
}

std::optional<YamlFields> YamlFields::OptionalMap(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return RequiredMap(key);
}

YAML::Node YamlFields::RequiredList(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (!value) FailMissing(key);
  if (!value.IsSequence()) Fail(key, "must be a list, got " + DescribeYamlValue(value));
  return value;
}

std::string YamlFields::Scalar(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (!value) FailMissing(key);
  if (!value.IsScalar()) Fail(key, "must be a single value, got " + DescribeYamlValue(value));
  return value.Scalar();
}

std::string YamlFields::RequiredString(const std::string& key) const {
  const std::string text = Scalar(key);
  if (text.empty()) Fail(key, "must not be empty");
  return text;
}

std::optional<std::string> YamlFields::OptionalString(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return RequiredString(key);
}

std::string YamlFields::RequiredChoice(const std::string& key, const std::vector<std::string>& allowed) const {
  if (!Has(key)) FailMissing(key, sim::JoinNames(allowed));
  const std::string text = Scalar(key);
  if (std::find(allowed.begin(), allowed.end(), text) == allowed.end()) {
    Fail(key, "must be one of " + sim::JoinNames(allowed) + ", got '" + sim::ExcerptForMessage(text) + "'" +
                  sim::DidYouMean(text, allowed));
  }
  return text;
}

int YamlFields::RequiredInt(const std::string& key) const {
  const std::string text = Scalar(key);
  const std::optional<int> value = sim::ParseIntegerText<int>(text);
  if (!value) Fail(key, "must be an integer, got '" + sim::ExcerptForMessage(text) + "'");
  return *value;
}

std::optional<int> YamlFields::OptionalInt(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return RequiredInt(key);
}

std::optional<int> YamlFields::OptionalIntIn(const std::string& key, int low, int high) const {
  if (!Has(key)) return std::nullopt;
  const std::string text = Scalar(key);
  const std::optional<int> value = sim::ParseIntegerText<int>(text);
  if (!value || *value < low || *value > high) {
    Fail(key, "must be an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "], got '" +
                  sim::ExcerptForMessage(text) + "'");
  }
  return value;
}

std::optional<std::uint64_t> YamlFields::OptionalUInt64(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  const std::string text = Scalar(key);
  const std::optional<std::uint64_t> value = sim::ParseIntegerText<std::uint64_t>(text);
  if (!value) Fail(key, "must be an integer in [0, 2^64), got '" + sim::ExcerptForMessage(text) + "'");
  return value;
}

double YamlFields::RequiredDouble(const std::string& key, std::optional<double> minimum_exclusive) const {
  const std::string text = Scalar(key);
  const std::optional<double> value = sim::ParseFiniteText(text);
  if (!value) Fail(key, "must be a finite number, got '" + sim::ExcerptForMessage(text) + "'");
  if (minimum_exclusive && *value <= *minimum_exclusive) {
    Fail(key, "must be greater than " + sim::FormatDoubleText(*minimum_exclusive) + ", got " +
                  sim::FormatDoubleText(*value));
  }
  return *value;
}

double YamlFields::OptionalDouble(const std::string& key, double fallback) const {
  return Has(key) ? RequiredDouble(key) : fallback;
}

std::optional<double> YamlFields::OptionalDoubleIn(const std::string& key, const NumberRange& range) const {
  if (!Has(key)) return std::nullopt;
  const std::string text = Scalar(key);
  const std::optional<double> value = sim::ParseFiniteText(text);
  if (!value || !range.Contains(*value)) {
    Fail(key, "must be a number in " + range.Text() + ", got '" + sim::ExcerptForMessage(text) + "'");
  }
  return value;
}

std::vector<int> YamlFields::RequiredIntList(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (!value) FailMissing(key);
  if (!value.IsSequence()) Fail(key, "must be a list of integers, got " + DescribeYamlValue(value));
  std::vector<int> list;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string text = value[i].IsScalar() ? value[i].Scalar() : std::string("<not a value>");
    const std::optional<int> item = sim::ParseIntegerText<int>(text);
    if (!item) {
      Fail(key + "[" + std::to_string(i) + "]", "must be an integer, got '" + sim::ExcerptForMessage(text) + "'");
    }
    list.push_back(*item);
  }
  return list;
}

}  // namespace sam::bridge
