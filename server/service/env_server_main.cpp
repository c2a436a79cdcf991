// sam_env_server: hosts simulated Spatial Action Maps environments over gRPC (sam.v1).
//   sam_env_server --port 50051 --env LargeColumns
// Flags beat the environment: SAM_HOST and SAM_PORT are defaults for --host and --port.
// SIGINT/SIGTERM: stop accepting, finish in-flight steps, close instances, exit 0.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <memory>

#include "server/cli/exit_codes.h"
#include "server/service/host_main.h"
#include "server/service/simulation_instances.h"
#include "server/sim/config.h"

namespace {

std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const auto& name : names) joined += (joined.empty() ? "" : ", ") + name;
  return joined;
}

}  // namespace

int main(int argc, char** argv) {
  sam::service::ServerFlags flags;
  CLI::App app{"sam_env_server: simulated Spatial Action Maps environments over gRPC (sam.v1.Environment)."};
  sam::service::AddServerFlags(app, flags,
                               "preset used when CreateEnv sends an empty config: " +
                                   JoinNames(sam::sim::PresetNames()));
  if (const auto exit_code = sam::cli::ParseFlags(app, argc, argv)) return *exit_code;

  sam::service::EnvServerOptions options;
  try {
    options = sam::service::ServerOptionsFromFlags(flags);
  } catch (const std::exception& error) {
    spdlog::critical("cannot start: {}", error.what());
    return sam::cli::kExitBadInput;
  }
  return sam::service::ServeUntilStopSignal(options, std::make_shared<sam::service::SimulationInstanceFactory>());
}
