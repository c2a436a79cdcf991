// The instance factory of sam_robot_bridge: CreateEnv claims a free station of the requested
// room (env_name) and builds its mirror simulation from the request's config.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "robot_bridge/bridge/station_pool.h"
#include "server/service/hosted_instance.h"

namespace sam::bridge {

class BridgeInstanceFactory final : public service::InstanceFactory {
 public:
  explicit BridgeInstanceFactory(std::shared_ptr<StationPool> pool);

  std::vector<std::string> EnvNames() const override;  // the stations' rooms
  // Throws service::BadRequestError naming the stations when none has the room, sim::ConfigError
  // for a bad config.
  void Check(const v1::CreateEnvRequest& request, const std::string& default_env_name) const override;
  // Throws as Check, and service::CapacityError when every station of the room is claimed.
  service::BuiltInstance Create(const service::InstanceRequest& request) override;

 private:
  std::shared_ptr<StationPool> pool_;
};

}  // namespace sam::bridge
