#include "learner/training/policy_behaviour.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace sam::learner {
namespace {

TargetKind KindOfValue(float overhead_value) {
  const int k = static_cast<int>(std::lround(overhead_value * 8.0f));
  return k >= 0 && k < kTargetKinds ? static_cast<TargetKind>(k) : TargetKind::kUnseen;
}

}  // namespace

const char* TargetKindName(TargetKind kind) {
  switch (kind) {
    case TargetKind::kUnseen: return "unseen";
    case TargetKind::kFloor: return "floor";
    case TargetKind::kObstacle: return "obstacle";
    case TargetKind::kReceptacle: return "receptacle";
    case TargetKind::kCube: return "cube";
    case TargetKind::kRobot: return "robot";
  }
  return "unseen";
}

void BehaviourRecorder::StartEpisode(int slot) {
  if (slot >= static_cast<int>(last_action_.size())) last_action_.resize(slot + 1, -1);
  last_action_[slot] = -1;
}

void BehaviourRecorder::Chose(int slot, int action, const sim::Observation& state, bool dense_map) {
  if (slot >= static_cast<int>(last_action_.size())) last_action_.resize(slot + 1, -1);
  if (last_action_[slot] == action) ++counts_.repeated_actions;
  last_action_[slot] = action;
  if (!dense_map) return;
  assert(action >= 0 && action < state.height * state.width);
  const int row = action / state.width, col = action % state.width;
  const float* overhead = state.data.data();  // channel 0
  ++counts_.targets[static_cast<int>(KindOfValue(overhead[action]))];
  const int r = BehaviourCounts::kNearCube_px;
  bool near_cube = false;
  for (int i = std::max(0, row - r); i <= std::min(state.height - 1, row + r) && !near_cube; ++i) {
    for (int j = std::max(0, col - r); j <= std::min(state.width - 1, col + r) && !near_cube; ++j) {
      near_cube = KindOfValue(overhead[i * state.width + j]) == TargetKind::kCube;
    }
  }
  if (near_cube) ++counts_.targets_near_cube;
}

void BehaviourRecorder::Stepped(const sim::StepInfo& info) {
  ++counts_.steps;
  if (info.collision) ++counts_.collisions;
  if (info.nonmovement) ++counts_.nonmovements;
  if (info.cubes > 0) ++counts_.delivering_steps;
  const double cube_partial_reward = info.reward + (info.collision ? collision_penalty_ : 0.0) +
                                     (info.nonmovement ? nonmovement_penalty_ : 0.0) - info.cubes;
  if (cube_partial_reward > BehaviourCounts::kPushReward) ++counts_.pushes_towards;
  if (cube_partial_reward < -BehaviourCounts::kPushReward) ++counts_.pushes_away;
}

nlohmann::json BehaviourJson(const BehaviourCounts& counts) {
  const double steps = std::max<std::int64_t>(1, counts.steps);
  std::int64_t targets = 0;
  for (std::int64_t n : counts.targets) targets += n;
  const double target_total = std::max<std::int64_t>(1, targets);
  nlohmann::json json;
  json["steps"] = counts.steps;
  json["collision_share"] = counts.collisions / steps;
  json["nonmovement_share"] = counts.nonmovements / steps;
  json["repeated_action_share"] = counts.repeated_actions / steps;
  json["push_towards_share"] = counts.pushes_towards / steps;
  json["push_away_share"] = counts.pushes_away / steps;
  json["delivering_step_share"] = counts.delivering_steps / steps;
  if (targets > 0) {
    nlohmann::json kinds;
    for (int k = 0; k < kTargetKinds; ++k) {
      kinds[TargetKindName(static_cast<TargetKind>(k))] = counts.targets[k] / target_total;
    }
    json["target_share"] = kinds;
    json["target_near_cube_share"] = counts.targets_near_cube / target_total;
  }
  return json;
}

}  // namespace sam::learner
