// What the sam.v1.Environment service hosts: instances behind one small interface, made by an
// instance factory. The service owns everything about the contract (status codes, tokens,
// capacity, workers, idle timeout, drain); a host (sam_env_server, sam_robot_bridge) differs
// only in the factory it gives the service.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "sam/v1/environment.pb.h"
#include "server/sim/environment.h"
#include "server/sim/environment_interface.h"

namespace sam::service {

// One hosted environment. Reset, Step, Scene and CameraViewPng run on the instance's worker
// thread, one at a time; Stop may come from any thread while they run. GetScene answers Scene()
// (nullopt before the first Reset: FAILED_PRECONDITION) with CameraViewPng().
class HostedInstance : public sim::EnvironmentInterface {
 public:
  // A robot bridge's camera debug view as a PNG; empty for a simulation.
  virtual std::string CameraViewPng() const { return {}; }
  // Halts whatever the instance moves in the world now (a real robot's wheels) and makes the
  // running Reset or Step, and any that starts before ClearStop, return promptly. Returns
  // promptly; `cause` says why, for the log ("CloseEnv", "idle timeout", "SIGTERM", "client
  // gone mid-Step").
  virtual void Stop(const std::string& cause) = 0;
  // Called by the service on the worker before each Reset or Step it lets through (none is
  // running then): a stop meant for an earlier call does not end this one.
  virtual void ClearStop() = 0;
};

// What the service asks a factory for; run on the worker that will host the instance.
struct InstanceRequest {
  const v1::CreateEnvRequest& request;
  const std::string& default_env_name;  // what a request without env_name means
  // Raised when a draining server abandons running work: Reset and Step must then throw
  // sim::StepAbandonedError at their next safe point. Outlives the instance.
  const std::atomic<bool>* abandon_flag = nullptr;
};

struct BuiltInstance {
  std::unique_ptr<HostedInstance> instance;
  std::string env_name;     // reported back in CreateEnvResponse.config.env_name
  v1::EnvConfig config;     // the resolved config, reported back (env_name set by the service)
  std::string description;  // for the log line, e.g. "seed 3" or "station table-1"
};

class InstanceFactory {
 public:
  virtual ~InstanceFactory() = default;
  // The env names CreateEnv accepts, for GetServerInfo.
  virtual std::vector<std::string> EnvNames() const = 0;
  // Refuses, on the calling thread and before any capacity is reserved, a request it could
  // never serve: throws sim::ConfigError or BadRequestError (status_from_exception.h).
  virtual void Check(const v1::CreateEnvRequest& request, const std::string& default_env_name) const = 0;
  // Builds the instance, on its worker. Throws the errors the status mapping knows: those of
  // Check, CapacityError when it has nothing free for the request.
  virtual BuiltInstance Create(const InstanceRequest& request) = 0;
};

}  // namespace sam::service
