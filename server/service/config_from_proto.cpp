#include "server/service/config_from_proto.h"

#include "server/client/env_config_wire.h"

namespace sam::service {

sim::EnvConfig BuildEnvConfig(const v1::EnvConfig& wire, std::optional<std::uint64_t> seed,
                              const std::string& default_env_name) {
  sim::EnvConfig config = sim::PresetConfig(wire.env_name().empty() ? default_env_name : wire.env_name());
  for (const auto& field : sim::EnvConfigFields()) {
    const sim::ConfigValue value = wire::ProtoFieldValue(wire, field.spec);
    if (!std::holds_alternative<std::monostate>(value)) sim::SetField(field, config, value);
  }
  for (const v1::ConfigOverride& entry : wire.overrides()) {
    sim::SetConfigValue(config, entry.key(), entry.value());
  }
  if (seed) config.random_seed = *seed;
  sim::ValidateConfig(config);
  return config;
}

}  // namespace sam::service
