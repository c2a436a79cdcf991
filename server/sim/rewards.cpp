#include "server/sim/rewards.h"

#include <cassert>

#include "server/sim/actions.h"
#include "server/sim/constants.h"
#include "server/sim/layout.h"

namespace sam::sim {

bool CubeOutOfPlay(double cube_z_m) {
  return cube_z_m > kWallHeight_m + 0.49 * kCubeWidth_m || cube_z_m < kCubeWidth_m / 4;
}

double CubeDistanceToReceptacle_m(const EnvConfig& config, Vec2 cube, Vec2 receptacle, const ConfigurationSpace* cspace,
                                  const ShortestPathField* receptacle_field) {
  if (!config.use_shortest_path_partial_rewards) return Distance(cube, receptacle);
  assert(cspace != nullptr && receptacle_field != nullptr);
  // The authors trace the path from the cube's field; ours is traced back through the
  // receptacle's, the same grid distances, so no field per cube is needed.
  const std::vector<Vec2> path =
      ShortestPathPositions(receptacle, cube, *cspace, *receptacle_field, /*check_straight=*/false, nullptr);
  double length_m = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) length_m += Distance(path[k - 1], path[k]);
  return length_m;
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

template <typename IsDelivered>
CubeStepOutcome StepCubeRewards::FinishWith(const std::vector<CubeInPlay>& cubes, const ConfigurationSpace& cspace,
                                            const ShortestPathField& receptacle_field, IsDelivered is_delivered) {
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
      const double final_distance_m =
          CubeDistanceToReceptacle_m(config_, cube->position_m, receptacle_m_, &start_cspace, &receptacle_field);
      outcome.reward += config_.partial_rewards_scale * (*start_distances_m_[cube->index] - final_distance_m);
    }
  }
  for (const CubeInPlay* cube : staying) {
    if (is_delivered(*cube)) {
      outcome.delivered.push_back(cube->index);
      outcome.reward += 1.0;
    }
  }
  return outcome;
}

CubeStepOutcome StepCubeRewards::Finish(const std::vector<CubeInPlay>& cubes, const ConfigurationSpace& cspace,
                                        const ShortestPathField& receptacle_field) {
  return FinishWith(cubes, cspace, receptacle_field, [this](const CubeInPlay& cube) {
    return CubeInReceptacle(cube.position_m, config_.room_length, config_.room_width);
  });
}

CubeStepOutcome StepCubeRewards::Finish(const std::vector<CubeInPlay>& cubes, const ConfigurationSpace& cspace,
                                        const ShortestPathField& receptacle_field, const std::set<int>& delivered) {
  return FinishWith(cubes, cspace, receptacle_field,
                    [&delivered](const CubeInPlay& cube) { return delivered.count(cube.index) > 0; });
}

}  // namespace sam::sim
