// The instances sam_env_server hosts: one simulation (sim::Environment) each, built from the
// request's config on top of a preset.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "server/service/hosted_instance.h"
#include "server/sim/environment.h"

namespace sam::service {

class SimulationInstance final : public HostedInstance {
 public:
  explicit SimulationInstance(std::unique_ptr<sim::Environment> environment);

  const sim::EnvSpec& spec() const override { return environment_->spec(); }
  const sim::Observation& Reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  const sim::StepResult& Step(int action) override;
  std::optional<sim::SceneSnapshot> Scene() const override;  // nullopt before the first Reset
  // A simulation moves nothing between calls and each step is bounded by its config, so there
  // is nothing to halt; a draining server abandons steps through the abandon flag instead.
  void Stop(const std::string& cause) override;
  void ClearStop() override;

 private:
  std::unique_ptr<sim::Environment> environment_;
};

class SimulationInstanceFactory final : public InstanceFactory {
 public:
  std::vector<std::string> EnvNames() const override;  // the presets
  void Check(const v1::CreateEnvRequest& request, const std::string& default_env_name) const override;
  // Preset, typed fields, overrides and seed as BuildEnvConfig; throws sim::ConfigError.
  BuiltInstance Create(const InstanceRequest& request) override;
};

}  // namespace sam::service
