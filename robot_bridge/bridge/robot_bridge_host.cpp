#include "robot_bridge/bridge/robot_bridge_host.h"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "robot_bridge/bridge/bridge_instance_factory.h"
#include "robot_bridge/bridge/station_pool.h"
#include "robot_bridge/config/config_error.h"
#include "server/cli/exit_codes.h"
#include "server/service/host_main.h"

namespace sam::bridge {

int RunRobotBridge(int argc, char** argv, const StationAssembly& assembly) {
  service::ServerFlags flags;
  flags.options.server_name = "sam_robot_bridge";
  flags.options.port = 50052;
  flags.options.service.default_env_name = "";
  std::string config_path;
  StationRunOptions run;

  CLI::App app{
      "sam_robot_bridge: the sam.v1.Environment service served by tracked real robots: each "
      "instance is one station (a room with its camera, tags and robot) of the bridge config."};
  auto* config_option =
      app.add_option("--config", config_path, "bridge config YAML: the stations")->check(CLI::ExistingFile);
  auto* fake_option = app.add_flag("--fake-world", run.fake_world,
                                   "serve a station whose real world is a second simulation seen by a synthetic camera "
                                   "(no hardware; with --config, its stations are simulated)");
  app.add_flag("--real-time", run.real_time, "run the fake world at wall-clock speed (to watch it)")
      ->needs(fake_option);
  service::AddServerFlags(app, flags, "room used when CreateEnv names none (default: the first station's room)");
  if (const auto exit_code = cli::ParseFlags(app, argc, argv)) return *exit_code;

  service::EnvServerOptions options;
  BridgeConfig config;
  try {
    options = service::ServerOptionsFromFlags(flags);
    if (!config_option->empty()) {
      config = LoadBridgeConfig(config_path);
    } else if (run.fake_world) {
      config = assembly.fake_world_config();
    } else {
      throw ConfigError("sam_robot_bridge needs --config FILE (the stations) or --fake-world");
    }
  } catch (const std::exception& error) {
    spdlog::critical("cannot start: {}", error.what());
    return cli::kExitBadInput;
  }
  const int num_stations = static_cast<int>(config.stations.size());
  if (options.service.default_env_name.empty()) options.service.default_env_name = config.stations.front().room;
  // More instances than stations could never be served, and each station's calls run on its own worker.
  if (app.get_option("--max-envs")->empty()) options.service.max_envs = num_stations;
  if (app.get_option("--threads")->empty()) options.service.threads = num_stations;

  const bool simulated_time = run.fake_world && !run.real_time;
  std::unique_ptr<Clock> clock =
      simulated_time ? std::unique_ptr<Clock>(std::make_unique<SimulatedClock>()) : std::make_unique<SystemClock>();
  std::shared_ptr<StationPool> pool;
  try {
    std::vector<ConfiguredStation> stations;
    for (const StationConfig& station : config.stations) {
      stations.push_back(ConfiguredStation{station, assembly.make_station(station, run, *clock)});
    }
    pool = std::make_shared<StationPool>(std::move(stations));
  } catch (const std::exception& error) {
    spdlog::critical("cannot start: {}", error.what());
    return cli::ExitCodeFor(error);
  }
  spdlog::info("{} station{} ({}), {} clock", num_stations, num_stations == 1 ? "" : "s",
               run.fake_world ? "fake world" : "real", simulated_time ? "simulated" : "system");
  const int code = service::ServeUntilStopSignal(options, std::make_shared<BridgeInstanceFactory>(pool));
  pool->StopAllRobots("sam_robot_bridge exiting");
  return code;
}

}  // namespace sam::bridge
