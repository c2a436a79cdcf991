#include "server/service/config_from_proto.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>

#include <charconv>
#include <cstdio>
#include <set>

namespace sam::service {

namespace {

using google::protobuf::FieldDescriptor;

// Fields of v1::EnvConfig that are not simulation knobs.
bool IsEnvelopeField(const FieldDescriptor* field) {
  return field->name() == "env_name" || field->name() == "overrides";
}

std::string DoubleText(double value) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

std::string FieldText(const google::protobuf::Message& message, const FieldDescriptor* field) {
  const auto* reflection = message.GetReflection();
  switch (field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE: return DoubleText(reflection->GetDouble(message, field));
    case FieldDescriptor::CPPTYPE_FLOAT: return DoubleText(reflection->GetFloat(message, field));
    case FieldDescriptor::CPPTYPE_INT32: return std::to_string(reflection->GetInt32(message, field));
    case FieldDescriptor::CPPTYPE_INT64: return std::to_string(reflection->GetInt64(message, field));
    case FieldDescriptor::CPPTYPE_UINT32: return std::to_string(reflection->GetUInt32(message, field));
    case FieldDescriptor::CPPTYPE_UINT64: return std::to_string(reflection->GetUInt64(message, field));
    case FieldDescriptor::CPPTYPE_BOOL: return reflection->GetBool(message, field) ? "true" : "false";
    case FieldDescriptor::CPPTYPE_STRING: return reflection->GetString(message, field);
    default:
      throw sim::ConfigError("config field '" + field->name() + "' has an unsupported wire type");
  }
}

template <typename Number>
Number ParseNumber(const std::string& key, const std::string& text) {
  Number value{};
  const auto parsed = std::from_chars(text.data(), text.data() + text.size(), value);
  if (parsed.ec != std::errc() || parsed.ptr != text.data() + text.size()) {
    throw sim::ConfigError("config key '" + key + "' has value '" + text +
                           "' that does not fit its wire field");
  }
  return value;
}

void SetFieldFromText(google::protobuf::Message* message, const FieldDescriptor* field,
                      const std::string& text) {
  const auto* reflection = message->GetReflection();
  const std::string& key = field->name();
  switch (field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE: reflection->SetDouble(message, field, std::stod(text)); break;
    case FieldDescriptor::CPPTYPE_FLOAT: reflection->SetFloat(message, field, std::stof(text)); break;
    case FieldDescriptor::CPPTYPE_INT32:
      reflection->SetInt32(message, field, ParseNumber<std::int32_t>(key, text)); break;
    case FieldDescriptor::CPPTYPE_INT64:
      reflection->SetInt64(message, field, ParseNumber<std::int64_t>(key, text)); break;
    case FieldDescriptor::CPPTYPE_UINT32:
      reflection->SetUInt32(message, field, ParseNumber<std::uint32_t>(key, text)); break;
    case FieldDescriptor::CPPTYPE_UINT64:
      reflection->SetUInt64(message, field, ParseNumber<std::uint64_t>(key, text)); break;
    case FieldDescriptor::CPPTYPE_BOOL: reflection->SetBool(message, field, text == "true"); break;
    case FieldDescriptor::CPPTYPE_STRING: reflection->SetString(message, field, text); break;
    default:
      throw sim::ConfigError("config field '" + key + "' has an unsupported wire type");
  }
}

}  // namespace

sim::EnvConfig BuildEnvConfig(const v1::EnvConfig& wire, std::optional<std::uint64_t> seed,
                              const std::string& default_env_name) {
  sim::EnvConfig config =
      sim::PresetConfig(wire.env_name().empty() ? default_env_name : wire.env_name());
  const auto* descriptor = wire.GetDescriptor();
  const auto* reflection = wire.GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* field = descriptor->field(i);
    if (IsEnvelopeField(field) || !reflection->HasField(wire, field)) continue;
    sim::SetConfigValue(config, field->name(), FieldText(wire, field));
  }
  for (const v1::ConfigOverride& entry : wire.overrides()) {
    sim::SetConfigValue(config, entry.key(), entry.value());
  }
  if (seed) config.random_seed = *seed;
  sim::ValidateConfig(config);
  return config;
}

void EnvConfigToProto(const sim::EnvConfig& config, v1::EnvConfig* out) {
  const auto* descriptor = out->GetDescriptor();
  for (const auto& [key, text] : sim::ConfigToKeyValues(config)) {
    const FieldDescriptor* field = descriptor->FindFieldByName(key);
    if (field == nullptr || IsEnvelopeField(field) || text == "null") continue;
    SetFieldFromText(out, field, text);
  }
}

std::vector<std::string> ConfigKeysMissingFromProto() {
  const auto* descriptor = v1::EnvConfig::descriptor();
  std::vector<std::string> missing;
  for (const std::string& key : sim::ConfigKeys()) {
    const FieldDescriptor* field = descriptor->FindFieldByName(key);
    if (field == nullptr || IsEnvelopeField(field)) missing.push_back(key);
  }
  return missing;
}

std::vector<std::string> ProtoFieldsNotConfigKeys() {
  const auto* descriptor = v1::EnvConfig::descriptor();
  std::vector<std::string> extra;
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* field = descriptor->field(i);
    if (!IsEnvelopeField(field) && !sim::IsConfigKey(field->name())) extra.push_back(field->name());
  }
  return extra;
}

}  // namespace sam::service
