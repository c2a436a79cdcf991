// sam.v1.EnvConfig -> sim::EnvConfig on the server. Every typed field of the message is named
// after a simulation config key and is read as its type through the config table
// (server/client/env_config_wire.h), so the wire and the simulation check values the same way.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sam/v1/environment.pb.h"
#include "server/sim/config.h"

namespace sam::service {

// Preset `env_name` (empty = `default_env_name`), then every present typed field, then
// `overrides` in order (text, as --set), then `seed` (when present) as random_seed;
// validated. Throws sim::ConfigError naming the key, the value and what is allowed.
sim::EnvConfig BuildEnvConfig(const v1::EnvConfig& wire, std::optional<std::uint64_t> seed,
                              const std::string& default_env_name);

}  // namespace sam::service
