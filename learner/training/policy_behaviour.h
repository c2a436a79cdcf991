// What a policy does, step by step, over evaluation episodes: how often it collides, does not
// move, repeats the action it took the step before, pushes cubes towards or away from the
// receptacle, and what lies at the pixel it chose (free floor, a cube, an obstacle, the
// receptacle, unseen space) in the overhead channel of the state it chose it on.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "server/sim/environment_interface.h"

namespace sam::learner {

// The overhead channel's classes (value = class / 8), as the simulation renders them.
enum class TargetKind { kUnseen = 0, kFloor, kObstacle, kReceptacle, kCube, kRobot };
inline constexpr int kTargetKinds = 6;
const char* TargetKindName(TargetKind kind);

struct BehaviourCounts {
  std::int64_t steps = 0;
  std::int64_t collisions = 0;
  std::int64_t nonmovements = 0;
  std::int64_t repeated_actions = 0;                 // the same action as the step before, in the same episode
  std::int64_t pushes_towards = 0;                   // the cubes' partial rewards add up to more than +kPushReward
  std::int64_t pushes_away = 0;                      // ... to less than -kPushReward
  std::int64_t delivering_steps = 0;                 // steps that delivered at least one cube
  std::array<std::int64_t, kTargetKinds> targets{};  // by TargetKind, spatial action maps only
  std::int64_t targets_near_cube = 0;                // a cube pixel within kNearCube_px of the target

  // Partial reward that counts as a push: the cubes' distances to the receptacle changed by 5 mm
  // in all (at the default scale of 2), more than the settling of cubes the robot only brushed.
  static constexpr double kPushReward = 0.01;
  static constexpr int kNearCube_px = 3;
};

class BehaviourRecorder {
 public:
  // The penalties of the environment, to take out of a step's reward what the cubes earned.
  BehaviourRecorder(double collision_penalty, double nonmovement_penalty)
      : collision_penalty_(collision_penalty), nonmovement_penalty_(nonmovement_penalty) {}

  // A new episode starts: the next action repeats nothing.
  void StartEpisode(int slot);
  // Slot `slot` takes `action`, chosen on `state`. `dense_map`: the action is a pixel of the
  // state (spatial action maps); otherwise only repeats are counted.
  void Chose(int slot, int action, const sim::Observation& state, bool dense_map);
  // The step that action took ended with `info`.
  void Stepped(const sim::StepInfo& info);

  const BehaviourCounts& counts() const { return counts_; }

 private:
  double collision_penalty_;
  double nonmovement_penalty_;
  std::vector<int> last_action_;  // by slot, -1 = none yet this episode
  BehaviourCounts counts_;
};

// Shares of the steps (and of the spatial targets), with the raw counts.
nlohmann::json BehaviourJson(const BehaviourCounts& counts);

}  // namespace sam::learner
