// One row of a config struct's table of keys: the key's FieldSpec and typed access to the
// member it names. Text, YAML, JSON and the wire are all driven from these rows, so adding a
// knob is one row (and, for the environment, one sam.v1.EnvConfig field of the same name).
#pragma once

#include <cassert>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "server/sim/config_value.h"

namespace sam::sim {

template <typename Config>
struct ConfigField {
  FieldSpec spec;
  std::function<ConfigValue(const Config&)> get;
  // Stores a value CheckValue accepted for `spec` (SetField checks, then calls this).
  std::function<void(Config&, const ConfigValue&)> store;
};

namespace config_field_detail {

template <typename T>
struct Scalar;
template <>
struct Scalar<bool> {
  static constexpr ValueType kType = ValueType::kBool;
};
template <>
struct Scalar<int> {
  static constexpr ValueType kType = ValueType::kInt32;
};
template <>
struct Scalar<std::uint64_t> {
  static constexpr ValueType kType = ValueType::kUInt64;
};
template <>
struct Scalar<double> {
  static constexpr ValueType kType = ValueType::kDouble;
};
template <>
struct Scalar<std::string> {
  static constexpr ValueType kType = ValueType::kString;
};

template <typename T>
struct Optional {
  static constexpr bool kNullable = false;
  using Value = T;
};
template <typename T>
struct Optional<std::optional<T>> {
  static constexpr bool kNullable = true;
  using Value = T;
};

}  // namespace config_field_detail

// A key for a member of type bool, int, std::uint64_t, double or std::string, or a
// std::optional of one of them (nullable: null clears it).
template <typename Config, typename Member>
ConfigField<Config> MemberField(std::string name, Member Config::*member, std::string doc,
                                std::vector<std::string> allowed = {}) {
  using Traits = config_field_detail::Optional<Member>;
  using Value = typename Traits::Value;
  ConfigField<Config> field;
  field.spec = FieldSpec{std::move(name), config_field_detail::Scalar<Value>::kType, Traits::kNullable,
                         std::move(allowed), std::move(doc)};
  field.get = [member](const Config& config) -> ConfigValue {
    if constexpr (Traits::kNullable) {
      if (!(config.*member)) return std::monostate{};
      return ConfigValue(std::in_place_type<Value>, *(config.*member));
    } else {
      return ConfigValue(std::in_place_type<Value>, config.*member);
    }
  };
  field.store = [member](Config& config, const ConfigValue& value) {
    if constexpr (Traits::kNullable) {
      if (std::holds_alternative<std::monostate>(value)) {
        (config.*member).reset();
        return;
      }
    }
    config.*member = std::get<Value>(value);
  };
  return field;
}

// A key for an enum member, written as one of the names in `names` (name, enumerator).
template <typename Config, typename Enum>
ConfigField<Config> EnumField(std::string name, Enum Config::*member, std::string doc,
                              std::vector<std::pair<std::string, Enum>> names) {
  std::vector<std::string> allowed;
  for (const auto& entry : names) allowed.push_back(entry.first);
  ConfigField<Config> field;
  field.spec = FieldSpec{std::move(name), ValueType::kString, false, std::move(allowed), std::move(doc)};
  field.get = [member, names](const Config& config) -> ConfigValue {
    for (const auto& [text, value] : names) {
      if (value == config.*member) return text;
    }
    assert(false && "an enumerator without a name in its config table");
    return names.front().first;
  };
  field.store = [member, names](Config& config, const ConfigValue& value) {
    for (const auto& [text, enumerator] : names) {
      if (text == std::get<std::string>(value)) config.*member = enumerator;
    }
  };
  return field;
}

template <typename Config>
const ConfigField<Config>* FindField(const std::vector<ConfigField<Config>>& table, std::string_view key) {
  for (const auto& field : table) {
    if (field.spec.name == key) return &field;
  }
  return nullptr;
}

template <typename Config>
std::vector<std::string> FieldNames(const std::vector<ConfigField<Config>>& table) {
  std::vector<std::string> names;
  for (const auto& field : table) names.push_back(field.spec.name);
  return names;
}

// Checks `value` against the key's spec (ConfigError naming both), then stores it.
template <typename Config>
void SetField(const ConfigField<Config>& field, Config& config, const ConfigValue& value) {
  CheckValue(field.spec, value);
  field.store(config, value);
}

template <typename Config>
void SetFieldFromText(const ConfigField<Config>& field, Config& config, std::string_view text) {
  field.store(config, ParseValueText(field.spec, text));
}

template <typename Config>
std::string FieldText(const ConfigField<Config>& field, const Config& config) {
  return FormatValueText(field.get(config));
}

}  // namespace sam::sim
