// Remote instances on sam_env_servers through sam_env_client: each slot's instance is a
// RemoteEnvironment wrapped in a ReconnectingEnvironment. The slots of one server share its
// channel until one is lost; a reconnection opens a fresh channel of its own.
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "learner/vector_env/reconnecting_environment.h"
#include "learner/vector_env/vector_env.h"
#include "server/client/env_client.h"

namespace sam::learner {

std::unique_ptr<VectorEnv> MakeRemoteVectorEnv(const sim::EnvConfig& config, const std::vector<std::string>& servers,
                                               int envs_per_server, const ServerConnection& connection) {
  if (servers.empty() || envs_per_server <= 0) {
    throw std::invalid_argument("--servers needs at least one server and --envs-per-server >= 1");
  }
  const std::vector<std::string> addresses = ExpandServerAddresses(servers);
  client::EnvRequest request;
  request.config = config;
  std::vector<std::shared_ptr<client::EnvClient>> channels;
  for (const auto& address : addresses) {
    channels.push_back(std::make_shared<client::EnvClient>(ClientOptionsFor(address, connection)));
  }
  const bool secured = connection.use_tls || !connection.token.empty();
  std::string description = std::to_string(addresses.size()) + " server(s) x " + std::to_string(envs_per_server) +
                            " instance(s)" + (secured ? " (secured)" : "");
  // Every instance is created now: a server that cannot be reached at start is a user error.
  auto make_instance = [&](int slot) -> std::unique_ptr<sim::EnvironmentInterface> {
    const std::shared_ptr<client::EnvClient>& channel = channels[slot / envs_per_server];
    const client::EnvClientOptions options = channel->options();
    std::unique_ptr<client::RemoteEnvironment> first;
    try {
      first = std::make_unique<client::RemoteEnvironment>(channel, request);
    } catch (const std::exception& error) {
      const std::string message = "cannot create an environment on server " + options.address + ": " + error.what();
      // A server refusing the config (INVALID_ARGUMENT) is bad input, as a config refused here is.
      const auto* refused = dynamic_cast<const client::EnvClientError*>(&error);
      if (refused != nullptr && refused->code() == client::RpcCode::kInvalidArgument) {
        throw std::invalid_argument(message);
      }
      throw std::runtime_error(message);
    }
    auto reconnect = [options, request, slot]() -> std::unique_ptr<sim::EnvironmentInterface> {
      auto instance =
          std::make_unique<client::RemoteEnvironment>(std::make_shared<client::EnvClient>(options), request);
      spdlog::info("slot {}: reconnected to {} (instance {})", slot, options.address, instance->env_id());
      return instance;
    };
    return std::make_unique<ReconnectingEnvironment>(std::move(first), std::move(reconnect), options.address, slot,
                                                     connection.retry_seed);
  };
  return std::make_unique<VectorEnv>(static_cast<int>(addresses.size()) * envs_per_server, make_instance,
                                     std::move(description));
}

}  // namespace sam::learner
