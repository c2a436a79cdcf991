#include "robot_bridge/bridge/bridge_instance.h"

namespace sam::bridge {

BridgeInstance::BridgeInstance(StationClaim claim, std::unique_ptr<sim::Environment> mirror,
                               const std::atomic<bool>* abandon_flag)
    : claim_(std::move(claim)), mirror_(std::move(mirror)), stop_(abandon_flag) {
  claim_.AttachStopSignal(&stop_);
}

BridgeInstance::~BridgeInstance() { claim_.Release(); }

const sim::Observation& BridgeInstance::Reset(std::optional<std::uint64_t>) {
  reset_done_ = false;
  const sim::Observation& observation = claim_.station().Reset(*mirror_, stop_);
  reset_done_ = true;
  return observation;
}

const sim::StepResult& BridgeInstance::Step(int action) {
  if (!reset_done_) {
    throw sim::EpisodeStateError("Step at station '" + station().name +
                                 "' before a successful Reset: Reset first (it waits until the table is set)");
  }
  return claim_.station().Step(*mirror_, action, stop_);
}

std::optional<sim::SceneSnapshot> BridgeInstance::Scene() const {
  if (!mirror_->episode_started()) return std::nullopt;
  return mirror_->Scene();
}

std::string BridgeInstance::CameraViewPng() const { return claim_.station().CameraViewPng(); }

void BridgeInstance::Stop(const std::string& cause) { claim_.StopRobot(cause); }

void BridgeInstance::ClearStop() { stop_.Clear(); }

}  // namespace sam::bridge
