#include "server/sim/config_value.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "server/sim/text_values.h"

namespace sam::sim {
namespace {

[[noreturn]] void Fail(const FieldSpec& spec, std::string_view text, std::string_view why) {
  throw ConfigError("config key '" + ExcerptForMessage(spec.name) + "': '" + ExcerptForMessage(text) + "' " +
                    std::string(why));
}

template <typename Int>
std::string IntegerRangeText() {
  return "is not an integer in [" + std::to_string(std::numeric_limits<Int>::min()) + ", " +
         std::to_string(std::numeric_limits<Int>::max()) + "]";
}

constexpr std::string_view kNotFinite =
    "is not a finite number (magnitudes below 2.2e-308 other than 0 are refused too)";

std::string_view TypeExpectation(ValueType type) {
  switch (type) {
    case ValueType::kBool: return "is not a boolean (allowed: true, false)";
    case ValueType::kInt32:
    case ValueType::kUInt64: return "is not an integer";
    case ValueType::kDouble: return "is not a number";
    case ValueType::kString: return "is not a string";
  }
  return "has the wrong type";
}

bool HoldsType(const ConfigValue& value, ValueType type) {
  switch (type) {
    case ValueType::kBool: return std::holds_alternative<bool>(value);
    case ValueType::kInt32: return std::holds_alternative<std::int32_t>(value);
    case ValueType::kUInt64: return std::holds_alternative<std::uint64_t>(value);
    case ValueType::kDouble: return std::holds_alternative<double>(value);
    case ValueType::kString: return std::holds_alternative<std::string>(value);
  }
  return false;
}

template <typename Int>
std::optional<Int> IntegerFromJson(const nlohmann::json& json) {
  if (json.is_number_unsigned()) {
    const auto value = json.get<std::uint64_t>();
    if (value <= static_cast<std::uint64_t>(std::numeric_limits<Int>::max())) return static_cast<Int>(value);
    return std::nullopt;
  }
  if (json.is_number_integer()) {
    const auto value = json.get<std::int64_t>();
    if (value >= static_cast<std::int64_t>(std::numeric_limits<Int>::min()) &&
        (value < 0 ||
         static_cast<std::uint64_t>(value) <= static_cast<std::uint64_t>(std::numeric_limits<Int>::max()))) {
      return static_cast<Int>(value);
    }
    return std::nullopt;
  }
  if (json.is_number_float()) return ParseIntegerText<Int>(FormatDoubleText(json.get<double>()));
  return std::nullopt;
}

}  // namespace

std::string_view ValueTypeName(ValueType type) {
  switch (type) {
    case ValueType::kBool: return "bool";
    case ValueType::kInt32: return "int32";
    case ValueType::kUInt64: return "uint64";
    case ValueType::kDouble: return "double";
    case ValueType::kString: return "string";
  }
  return "?";
}

ConfigValue ParseValueText(const FieldSpec& spec, std::string_view text) {
  if (spec.nullable && IsNullText(text)) return std::monostate{};
  ConfigValue value;
  switch (spec.type) {
    case ValueType::kBool:
      if (auto parsed = ParseBoolText(text)) {
        value = *parsed;
      } else {
        Fail(spec, text, "is not a boolean (allowed: " + JoinNames(BoolSpellings()) + ")");
      }
      break;
    case ValueType::kInt32:
      if (auto parsed = ParseIntegerText<std::int32_t>(text)) {
        value = *parsed;
      } else {
        Fail(spec, text, IntegerRangeText<std::int32_t>());
      }
      break;
    case ValueType::kUInt64:
      if (auto parsed = ParseIntegerText<std::uint64_t>(text)) {
        value = *parsed;
      } else {
        Fail(spec, text, IntegerRangeText<std::uint64_t>());
      }
      break;
    case ValueType::kDouble:
      if (auto parsed = ParseFiniteText(text)) {
        value = *parsed;
      } else {
        Fail(spec, text, kNotFinite);
      }
      break;
    case ValueType::kString: value = std::string(text); break;
  }
  CheckValue(spec, value);
  return value;
}

std::string FormatValueText(const ConfigValue& value) {
  struct Printer {
    std::string operator()(std::monostate) const { return "null"; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int32_t i) const { return std::to_string(i); }
    std::string operator()(std::uint64_t u) const { return std::to_string(u); }
    std::string operator()(double d) const { return FormatDoubleText(d); }
    std::string operator()(const std::string& s) const { return s; }
  };
  return std::visit(Printer{}, value);
}

void CheckValue(const FieldSpec& spec, const ConfigValue& value) {
  if (std::holds_alternative<std::monostate>(value)) {
    if (spec.nullable) return;
    Fail(spec, "null", "is not allowed: the key needs a value of type " + std::string(ValueTypeName(spec.type)));
  }
  if (!HoldsType(value, spec.type)) Fail(spec, FormatValueText(value), TypeExpectation(spec.type));
  if (const double* number = std::get_if<double>(&value)) {
    if (!std::isfinite(*number) || (*number != 0.0 && std::fpclassify(*number) != FP_NORMAL)) {
      Fail(spec, FormatValueText(value), kNotFinite);
    }
  }
  if (const std::string* text = std::get_if<std::string>(&value)) {
    if (!spec.allowed.empty() && std::find(spec.allowed.begin(), spec.allowed.end(), *text) == spec.allowed.end()) {
      throw ConfigError("config key '" + spec.name + "': unknown value '" + ExcerptForMessage(*text) +
                        "' (allowed: " + JoinNames(spec.allowed) + ")");
    }
  }
}

nlohmann::json ValueToJson(const ConfigValue& value) {
  struct ToJson {
    nlohmann::json operator()(std::monostate) const { return nullptr; }
    nlohmann::json operator()(bool b) const { return b; }
    nlohmann::json operator()(std::int32_t i) const { return i; }
    nlohmann::json operator()(std::uint64_t u) const { return u; }
    nlohmann::json operator()(double d) const { return d; }  // printed as the shortest text that reads back
    nlohmann::json operator()(const std::string& s) const { return s; }
  };
  return std::visit(ToJson{}, value);
}

ConfigValue ValueFromJson(const FieldSpec& spec, const nlohmann::json& json) {
  if (json.is_null()) {
    CheckValue(spec, std::monostate{});
    return std::monostate{};
  }
  ConfigValue value;
  bool typed = false;
  switch (spec.type) {
    case ValueType::kBool:
      if (json.is_boolean()) {
        value = json.get<bool>();
        typed = true;
      }
      break;
    case ValueType::kInt32:
      if (auto parsed = IntegerFromJson<std::int32_t>(json)) {
        value = *parsed;
        typed = true;
      } else if (json.is_number()) {
        Fail(spec, json.dump(), IntegerRangeText<std::int32_t>());
      }
      break;
    case ValueType::kUInt64:
      if (auto parsed = IntegerFromJson<std::uint64_t>(json)) {
        value = *parsed;
        typed = true;
      } else if (json.is_number()) {
        Fail(spec, json.dump(), IntegerRangeText<std::uint64_t>());
      }
      break;
    case ValueType::kDouble:
      if (json.is_number()) {
        value = json.get<double>();
        typed = true;
      }
      break;
    case ValueType::kString:
      if (json.is_string()) {
        value = json.get<std::string>();
        typed = true;
      }
      break;
  }
  if (!typed) Fail(spec, json.dump(), TypeExpectation(spec.type));
  CheckValue(spec, value);
  return value;
}

}  // namespace sam::sim
