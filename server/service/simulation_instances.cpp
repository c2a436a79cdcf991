#include "server/service/simulation_instances.h"

#include "server/client/env_config_wire.h"
#include "server/service/config_from_proto.h"
#include "server/sim/config.h"

namespace sam::service {

namespace {

// The preset an instance was built from, as reported back: the one named, or, when the request
// named none, the preset its resolved config equals (any seed), else the default it started
// from. (A client that sends every knob as a typed field and no name gets the preset its
// knobs describe, not the server's --env.)
std::string BuiltFromName(const v1::EnvConfig& request, const sim::EnvConfig& resolved,
                          const std::string& default_name) {
  if (!request.env_name().empty()) return request.env_name();
  for (const std::string& name : sim::PresetNames()) {
    sim::EnvConfig preset = sim::PresetConfig(name);
    preset.random_seed = resolved.random_seed;
    if (preset == resolved) return name;
  }
  return default_name;
}

std::optional<std::uint64_t> SeedOf(const v1::CreateEnvRequest& request) {
  return request.has_seed() ? std::optional<std::uint64_t>(request.seed()) : std::nullopt;
}

}  // namespace

SimulationInstance::SimulationInstance(std::unique_ptr<sim::Environment> environment)
    : environment_(std::move(environment)) {}

const sim::Observation& SimulationInstance::Reset(std::optional<std::uint64_t> seed) {
  return environment_->Reset(seed);
}

const sim::StepResult& SimulationInstance::Step(int action) { return environment_->Step(action); }

std::optional<sim::SceneSnapshot> SimulationInstance::Scene() const {
  if (!environment_->episode_started()) return std::nullopt;
  return environment_->Scene();
}

void SimulationInstance::Stop(const std::string&) {}

void SimulationInstance::ClearStop() {}

std::vector<std::string> SimulationInstanceFactory::EnvNames() const { return sim::PresetNames(); }

void SimulationInstanceFactory::Check(const v1::CreateEnvRequest& request, const std::string& default_env_name) const {
  BuildEnvConfig(request.config(), SeedOf(request), default_env_name);
}

BuiltInstance SimulationInstanceFactory::Create(const InstanceRequest& request) {
  const v1::CreateEnvRequest& wire = request.request;
  const sim::EnvConfig config = BuildEnvConfig(wire.config(), SeedOf(wire), request.default_env_name);
  BuiltInstance built;
  built.env_name = BuiltFromName(wire.config(), config, request.default_env_name);
  auto environment = std::make_unique<sim::Environment>(config);
  environment->SetAbandonFlag(request.abandon_flag);
  built.instance = std::make_unique<SimulationInstance>(std::move(environment));
  sam::wire::EnvConfigToProto(config, &built.config);
  built.description = "seed " + (config.random_seed ? std::to_string(*config.random_seed) : std::string("default"));
  return built;
}

}  // namespace sam::service
