#include "server/sim/rewards.h"

#include <cassert>

#include "server/sim/constants.h"
#include "server/sim/layout.h"

namespace sam::sim {

bool CubeOutOfPlay(double cube_z_m) {
  return cube_z_m > kWallHeight_m + 0.49 * kCubeWidth_m || cube_z_m < kCubeWidth_m / 4;
}

std::optional<double> CubeDistanceToReceptacle_m(const EnvConfig& config, Vec2 cube, Vec2 receptacle,
                                                 const ConfigurationSpace* cspace,
                                                 const ShortestPathField* receptacle_field) {
  if (!config.use_shortest_path_partial_rewards) return Distance(cube, receptacle);
  assert(cspace != nullptr && receptacle_field != nullptr);
  const Pixel pixel = cspace->NearestFree(cspace->geometry().PositionToPixel(cube));
  if (!receptacle_field->Reachable(pixel)) return std::nullopt;
  return receptacle_field->DistancePx(pixel) / kPixelsPerMeter;
}

StepCubeRewards::StepCubeRewards(const EnvConfig& config, Vec2 receptacle_m)
    : config_(config), receptacle_m_(receptacle_m) {}

bool StepCubeRewards::UsesStartSpace() const {
  return config_.use_shortest_path_partial_rewards && config_.partial_rewards_scale != 0.0;
}

void StepCubeRewards::Start(const std::vector<CubeInPlay>& cubes, const ConfigurationSpace& cspace,
                            const ShortestPathField& receptacle_field) {
  measuring_ = true;
  start_cspace_kept_ = false;
  start_distances_m_.assign(start_distances_m_.size(), std::nullopt);
  if (config_.partial_rewards_scale == 0.0) return;
  for (const CubeInPlay& cube : cubes) {
    if (cube.index >= static_cast<int>(start_distances_m_.size())) start_distances_m_.resize(cube.index + 1);
    start_distances_m_[cube.index] =
        CubeDistanceToReceptacle_m(config_, cube.position_m, receptacle_m_, &cspace, &receptacle_field);
  }
}

void StepCubeRewards::BeforeConfigurationSpaceChanges(const ConfigurationSpace& cspace) {
  if (!measuring_ || start_cspace_kept_ || !UsesStartSpace()) return;
  if (start_cspace_) {
    *start_cspace_ = cspace;  // same map size: the grids' storage is reused
  } else {
    start_cspace_.emplace(cspace);
  }
  start_cspace_kept_ = true;
}

CubeStepOutcome StepCubeRewards::Finish(const std::vector<CubeInPlay>& cubes, const ConfigurationSpace& cspace,
                                        const ShortestPathField& receptacle_field) {
  assert(measuring_);
  measuring_ = false;
  const ConfigurationSpace& start_cspace = start_cspace_kept_ ? *start_cspace_ : cspace;
  CubeStepOutcome outcome;
  std::vector<const CubeInPlay*> staying;
  staying.reserve(cubes.size());
  for (const CubeInPlay& cube : cubes) {
    if (CubeOutOfPlay(cube.z_m)) {
      outcome.out_of_play.push_back(cube.index);
    } else {
      staying.push_back(&cube);
    }
  }
  // The sums run in cube order, partial rewards first, as the authors add them.
  if (config_.partial_rewards_scale != 0.0) {
    for (const CubeInPlay* cube : staying) {
      if (cube->index >= static_cast<int>(start_distances_m_.size()) || !start_distances_m_[cube->index]) continue;
      const auto final_distance =
          CubeDistanceToReceptacle_m(config_, cube->position_m, receptacle_m_, &start_cspace, &receptacle_field);
      if (final_distance)
        outcome.reward += config_.partial_rewards_scale * (*start_distances_m_[cube->index] - *final_distance);
    }
  }
  for (const CubeInPlay* cube : staying) {
    if (CubeInReceptacle(cube->position_m, config_.room_length, config_.room_width)) {
      outcome.delivered.push_back(cube->index);
      outcome.reward += 1.0;
    }
  }
  return outcome;
}

}  // namespace sam::sim
