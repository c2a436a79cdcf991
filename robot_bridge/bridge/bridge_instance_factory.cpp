#include "robot_bridge/bridge/bridge_instance_factory.h"

#include "robot_bridge/bridge/bridge_instance.h"
#include "server/service/config_from_proto.h"

namespace sam::bridge {

BridgeInstanceFactory::BridgeInstanceFactory(std::shared_ptr<StationPool> pool) : pool_(std::move(pool)) {}

std::vector<std::string> BridgeInstanceFactory::EnvNames() const { return pool_->Rooms(); }

service::BuiltInstance BridgeInstanceFactory::Create(const service::InstanceRequest& request) {
  const v1::CreateEnvRequest& wire = request.request;
  const std::string room = wire.config().env_name().empty() ? request.default_env_name : wire.config().env_name();
  const std::optional<std::uint64_t> seed = wire.has_seed() ? std::optional<std::uint64_t>(wire.seed()) : std::nullopt;
  // The room and the config first: a bad one claims nothing.
  pool_->RequireRoom(room);
  const sim::EnvConfig config = service::BuildEnvConfig(wire.config(), seed, request.default_env_name);
  StationClaim claim = pool_->Claim(room);
  auto mirror = std::make_unique<sim::Environment>(config);
  mirror->SetAbandonFlag(request.abandon_flag);

  service::BuiltInstance built;
  built.env_name = room;
  built.description = "station " + claim.config().name;
  service::EnvConfigToProto(config, &built.config);
  built.instance = std::make_unique<BridgeInstance>(std::move(claim), std::move(mirror), request.abandon_flag);
  return built;
}

}  // namespace sam::bridge
