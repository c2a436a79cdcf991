// What the main() of every Environment host shares (sam_env_server, sam_robot_bridge): the
// server flags (address, capacity, tokens, TLS, limits, logging), and serving until SIGINT or
// SIGTERM, which stop every instance (a robot's wheels) with the signal's name as the cause.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "server/service/env_server.h"
#include "server/service/hosted_instance.h"

namespace sam::service {

struct ServerFlags {
  EnvServerOptions options;  // its values are the defaults the flags show
  double idle_timeout_s = 1800.0;
  double stats_interval_s = 10.0;
  std::string log_level = "info";
  std::string token_file;
};

// Adds the server flags to `app`, bound to `flags`; `env_help` describes --env (the env names).
void AddServerFlags(CLI::App& app, ServerFlags& flags, const std::string& env_help);

// After parsing: logs to stderr at --log-level under `flags.options.server_name`, turns the
// seconds into durations, reads --token-file (or SAM_TOKEN when no token was given). Throws
// std::runtime_error naming a token file it cannot use.
EnvServerOptions ServerOptionsFromFlags(const ServerFlags& flags);

// Starts an EnvServer over `factory`, prints "<server_name> ready on <address>" on stdout, and
// serves until SIGINT or SIGTERM; then shuts down (cause "SIGINT"/"SIGTERM"). Returns the exit
// code: 0 after a clean shutdown; when the server cannot start (logged), 2 for a configuration it
// refuses (a default env it does not serve) and 1 otherwise (a port in use).
int ServeUntilStopSignal(const EnvServerOptions& options, std::shared_ptr<InstanceFactory> factory);

}  // namespace sam::service
