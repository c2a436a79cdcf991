#include "robot_bridge/bridge/bridge_instance_factory.h"

#include "robot_bridge/bridge/bridge_instance.h"
#include "server/client/env_config_wire.h"
#include "server/service/config_from_proto.h"

namespace sam::bridge {

BridgeInstanceFactory::BridgeInstanceFactory(std::shared_ptr<StationPool> pool) : pool_(std::move(pool)) {}

std::vector<std::string> BridgeInstanceFactory::EnvNames() const { return pool_->Rooms(); }

namespace {

std::string RoomOf(const v1::CreateEnvRequest& request, const std::string& default_env_name) {
  return request.config().env_name().empty() ? default_env_name : request.config().env_name();
}

sim::EnvConfig MirrorConfig(const v1::CreateEnvRequest& request, const std::string& default_env_name) {
  const std::optional<std::uint64_t> seed =
      request.has_seed() ? std::optional<std::uint64_t>(request.seed()) : std::nullopt;
  return service::BuildEnvConfig(request.config(), seed, default_env_name);
}

}  // namespace

void BridgeInstanceFactory::Check(const v1::CreateEnvRequest& request, const std::string& default_env_name) const {
  pool_->RequireRoom(RoomOf(request, default_env_name));
  MirrorConfig(request, default_env_name);
}

service::BuiltInstance BridgeInstanceFactory::Create(const service::InstanceRequest& request) {
  const std::string room = RoomOf(request.request, request.default_env_name);
  // The room and the config first: a bad one claims nothing.
  pool_->RequireRoom(room);
  const sim::EnvConfig config = MirrorConfig(request.request, request.default_env_name);
  StationClaim claim = pool_->Claim(room);
  auto mirror = std::make_unique<sim::Environment>(config);
  mirror->SetAbandonFlag(request.abandon_flag);

  service::BuiltInstance built;
  built.env_name = room;
  built.description = "station " + claim.config().name;
  wire::EnvConfigToProto(config, &built.config);
  built.instance = std::make_unique<BridgeInstance>(std::move(claim), std::move(mirror), request.abandon_flag);
  return built;
}

}  // namespace sam::bridge
