// One instance of sam_robot_bridge: a claimed station (camera, tracker, robot) and the mirror
// simulation its observations are built in. The safety stops reach it through Stop (the
// service calls it on CloseEnv, idle timeout, SIGINT/SIGTERM and a client gone mid-call), and
// destroying it releases the station.
#pragma once

#include <memory>
#include <string>

#include "robot_bridge/bridge/station_pool.h"
#include "robot_bridge/bridge/stop_signal.h"
#include "server/service/hosted_instance.h"
#include "server/sim/environment.h"

namespace sam::bridge {

class BridgeInstance final : public service::HostedInstance {
 public:
  // `mirror` is built from the station's room; `abandon_flag` is the server's (may be null).
  BridgeInstance(StationClaim claim, std::unique_ptr<sim::Environment> mirror, const std::atomic<bool>* abandon_flag);
  ~BridgeInstance() override;  // releases the station (its robot stopped)

  const sim::EnvSpec& spec() const override { return mirror_->spec(); }
  // The seed is ignored: a person sets the table, the bridge cannot choose the layout.
  const sim::Observation& Reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  // Throws sim::EpisodeStateError before the first successful Reset.
  const sim::StepResult& Step(int action) override;
  // The mirror's scene (nullopt before the first Reset) and the station's camera debug view.
  std::optional<sim::SceneSnapshot> Scene() const override;
  std::string CameraViewPng() const override;
  void Stop(const std::string& cause) override;
  void ClearStop() override;

  const StationConfig& station() const { return claim_.config(); }

 private:
  StationClaim claim_;
  std::unique_ptr<sim::Environment> mirror_;
  StopSignal stop_;
  bool reset_done_ = false;  // on the worker only
};

}  // namespace sam::bridge
