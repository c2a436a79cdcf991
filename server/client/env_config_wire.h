// sim::EnvConfig <-> sam.v1.EnvConfig through the config table (sim::EnvConfigFields()): each
// key is the typed field of the same name, read and written as its type (a double travels as
// a double, never as text). Shared by the client, which sends configs, and the service, which
// builds them from requests and sends back the resolved one.
#pragma once

#include <string_view>
#include <vector>

#include "sam/v1/environment.pb.h"
#include "server/sim/config.h"

namespace sam::wire {

// The typed field named after `spec`, or null when the message has none of that name and type.
const google::protobuf::FieldDescriptor* ProtoFieldFor(const sim::FieldSpec& spec);

// The value of the field for `spec` in `wire` (null when absent).
sim::ConfigValue ProtoFieldValue(const v1::EnvConfig& wire, const sim::FieldSpec& spec);
// Sets the field for `spec` to `value`; null clears it (absent = the preset's value).
void SetProtoField(v1::EnvConfig* wire, const sim::FieldSpec& spec, const sim::ConfigValue& value);

// Every non-null knob as a typed field, null knobs left absent: the resolved config a
// CreateEnvResponse carries. env_name is left to the caller.
void EnvConfigToProto(const sim::EnvConfig& config, v1::EnvConfig* out);

// What a client sends to have exactly `config` built, whatever the server's presets: every
// knob as a typed field, and each null knob as the override "<key>" = "null" (proto3 field
// presence cannot say null; overrides are the wire's one way to). env_name is left empty.
v1::EnvConfig EnvConfigRequest(const sim::EnvConfig& config);

// Sets knob `key` from its --set text form ("0.25", "true", "null", "large_columns") as a
// typed field (null as the override above). Throws sim::ConfigError naming an unknown key or
// a bad value, as the server would.
void SetProtoFieldFromText(v1::EnvConfig* wire, std::string_view key, std::string_view text);

// The keys of `fields` with no typed field of the same name and type in sam.v1.EnvConfig, and
// the typed fields (env_name and overrides aside) that are not keys of `fields`. Both are
// empty while the contract and the simulation agree.
std::vector<std::string> KeysMissingFromProto(const std::vector<sim::FieldSpec>& fields);
std::vector<std::string> ProtoFieldsNotKeys(const std::vector<sim::FieldSpec>& fields);

// The specs of sim::EnvConfigFields().
std::vector<sim::FieldSpec> EnvConfigSpecs();

}  // namespace sam::wire
