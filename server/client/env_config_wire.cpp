#include "server/client/env_config_wire.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <algorithm>
#include <cassert>

namespace sam::wire {
namespace {

using google::protobuf::FieldDescriptor;

// Fields of v1::EnvConfig that are not simulation knobs.
bool IsEnvelopeField(const FieldDescriptor* field) {
  return field->name() == "env_name" || field->name() == "overrides";
}

FieldDescriptor::CppType WireTypeOf(sim::ValueType type) {
  switch (type) {
    case sim::ValueType::kBool: return FieldDescriptor::CPPTYPE_BOOL;
    case sim::ValueType::kInt32: return FieldDescriptor::CPPTYPE_INT32;
    case sim::ValueType::kUInt64: return FieldDescriptor::CPPTYPE_UINT64;
    case sim::ValueType::kDouble: return FieldDescriptor::CPPTYPE_DOUBLE;
    case sim::ValueType::kString: return FieldDescriptor::CPPTYPE_STRING;
  }
  return FieldDescriptor::MAX_CPPTYPE;
}

const FieldDescriptor& RequireField(const sim::FieldSpec& spec) {
  const FieldDescriptor* field = ProtoFieldFor(spec);
  // A key without its field is caught by KeysMissingFromProto's test, not at run time.
  assert(field != nullptr && "a config key without a typed sam.v1.EnvConfig field");
  return *field;
}

// The server applies overrides after the typed fields, so a knob set again must lose any
// override an earlier setting of it left.
void DropOverrides(v1::EnvConfig* wire, const std::string& key) {
  auto* overrides = wire->mutable_overrides();
  overrides->erase(std::remove_if(overrides->begin(), overrides->end(),
                                  [&](const v1::ConfigOverride& entry) { return entry.key() == key; }),
                   overrides->end());
}

// Sets the knob to `value`: a typed field, or for null the override "null".
void SetKnob(v1::EnvConfig* wire, const sim::FieldSpec& spec, const sim::ConfigValue& value) {
  DropOverrides(wire, spec.name);
  SetProtoField(wire, spec, value);
  if (std::holds_alternative<std::monostate>(value)) {
    v1::ConfigOverride* entry = wire->add_overrides();
    entry->set_key(spec.name);
    entry->set_value("null");
  }
}

}  // namespace

const FieldDescriptor* ProtoFieldFor(const sim::FieldSpec& spec) {
  const FieldDescriptor* field = v1::EnvConfig::descriptor()->FindFieldByName(spec.name);
  if (field == nullptr || IsEnvelopeField(field) || field->is_repeated() || !field->has_presence() ||
      field->cpp_type() != WireTypeOf(spec.type)) {
    return nullptr;
  }
  return field;
}

sim::ConfigValue ProtoFieldValue(const v1::EnvConfig& wire, const sim::FieldSpec& spec) {
  const FieldDescriptor& field = RequireField(spec);
  const auto* reflection = wire.GetReflection();
  if (!reflection->HasField(wire, &field)) return std::monostate{};
  switch (spec.type) {
    case sim::ValueType::kBool: return reflection->GetBool(wire, &field);
    case sim::ValueType::kInt32: return reflection->GetInt32(wire, &field);
    case sim::ValueType::kUInt64: return reflection->GetUInt64(wire, &field);
    case sim::ValueType::kDouble: return reflection->GetDouble(wire, &field);
    case sim::ValueType::kString: return reflection->GetString(wire, &field);
  }
  return std::monostate{};
}

void SetProtoField(v1::EnvConfig* wire, const sim::FieldSpec& spec, const sim::ConfigValue& value) {
  const FieldDescriptor& field = RequireField(spec);
  const auto* reflection = wire->GetReflection();
  if (std::holds_alternative<std::monostate>(value)) {
    reflection->ClearField(wire, &field);
    return;
  }
  switch (spec.type) {
    case sim::ValueType::kBool: reflection->SetBool(wire, &field, std::get<bool>(value)); break;
    case sim::ValueType::kInt32: reflection->SetInt32(wire, &field, std::get<std::int32_t>(value)); break;
    case sim::ValueType::kUInt64: reflection->SetUInt64(wire, &field, std::get<std::uint64_t>(value)); break;
    case sim::ValueType::kDouble: reflection->SetDouble(wire, &field, std::get<double>(value)); break;
    case sim::ValueType::kString: reflection->SetString(wire, &field, std::get<std::string>(value)); break;
  }
}

void EnvConfigToProto(const sim::EnvConfig& config, v1::EnvConfig* out) {
  for (const auto& field : sim::EnvConfigFields()) SetProtoField(out, field.spec, field.get(config));
}

v1::EnvConfig EnvConfigRequest(const sim::EnvConfig& config) {
  v1::EnvConfig wire;
  for (const auto& field : sim::EnvConfigFields()) SetKnob(&wire, field.spec, field.get(config));
  return wire;
}

void SetProtoFieldFromText(v1::EnvConfig* wire, std::string_view key, std::string_view text) {
  sim::EnvConfig probe;
  sim::SetConfigValue(probe, key, text);  // the simulation's own errors for a bad key or value
  const auto& field = *sim::FindField(sim::EnvConfigFields(), key);
  SetKnob(wire, field.spec, field.get(probe));
}

std::vector<std::string> KeysMissingFromProto(const std::vector<sim::FieldSpec>& fields) {
  std::vector<std::string> missing;
  for (const sim::FieldSpec& spec : fields) {
    if (ProtoFieldFor(spec) == nullptr) missing.push_back(spec.name);
  }
  return missing;
}

std::vector<std::string> ProtoFieldsNotKeys(const std::vector<sim::FieldSpec>& fields) {
  const auto* descriptor = v1::EnvConfig::descriptor();
  std::vector<std::string> extra;
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* field = descriptor->field(i);
    const bool is_key = std::any_of(fields.begin(), fields.end(),
                                    [&](const sim::FieldSpec& spec) { return spec.name == field->name(); });
    if (!IsEnvelopeField(field) && !is_key) extra.push_back(field->name());
  }
  return extra;
}

std::vector<sim::FieldSpec> EnvConfigSpecs() {
  std::vector<sim::FieldSpec> specs;
  for (const auto& field : sim::EnvConfigFields()) specs.push_back(field.spec);
  return specs;
}

}  // namespace sam::wire
