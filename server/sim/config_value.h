// One typed config value and the one parser, printer and checker every config reader shares:
// --set text, YAML scalars, JSON values and sam.v1.EnvConfig fields all become a ConfigValue
// through here, so "1", "true", "0.1" and "null" mean one thing wherever they are read.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace sam::sim {

// A bad configuration value or name: the message names the key, the value and what is allowed.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class ValueType { kBool, kInt32, kUInt64, kDouble, kString };

std::string_view ValueTypeName(ValueType type);  // "bool", "int32", "uint64", "double", "string"

// std::monostate is null (only nullable fields hold it).
using ConfigValue = std::variant<std::monostate, bool, std::int32_t, std::uint64_t, double, std::string>;

// What a key is, apart from where it lives in its struct.
struct FieldSpec {
  std::string name;
  ValueType type = ValueType::kString;
  bool nullable = false;
  std::vector<std::string> allowed;  // strings only: the accepted values; empty = any string
  std::string doc;
};

// Text to a value of `spec`'s type: the --set and YAML form. Booleans: true/True/TRUE/1 and
// false/False/FALSE/0 (yes/no/on/off are refused: YAML 1.1 reads them as booleans, YAML 1.2
// as strings). Null (nullable fields only): null, ~, None or empty. Numbers: the whole text, as
// std::from_chars reads it; integers also as an integral float ("10.0"). Throws ConfigError
// naming the key, the text and what is allowed; the value is checked as CheckValue does.
ConfigValue ParseValueText(const FieldSpec& spec, std::string_view text);

// The shortest text ParseValueText reads back as the same value ("null" for null).
std::string FormatValueText(const ConfigValue& value);

// Throws ConfigError unless `value` holds `spec`'s type (or null for a nullable field), is a
// finite double of normal magnitude or 0 (subnormals do not survive every reader's printing),
// and is one of `spec.allowed` for a string with allowed values.
void CheckValue(const FieldSpec& spec, const ConfigValue& value);

// JSON: doubles as JSON numbers with a fraction or exponent, integers as integers, null as null.
nlohmann::json ValueToJson(const ConfigValue& value);
// JSON to a value of `spec`'s type, strictly typed (a boolean is true or false, not 1); an
// integral JSON float is an integer. Checked as CheckValue does; throws ConfigError.
ConfigValue ValueFromJson(const FieldSpec& spec, const nlohmann::json& json);

}  // namespace sam::sim
