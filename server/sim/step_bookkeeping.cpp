#include "server/sim/step_bookkeeping.h"

#include <cmath>

#include "server/sim/constants.h"

namespace sam::sim {

void FinishStepInfo(const EnvConfig& config, const StepInfo& previous, const StepEnd& end, int& inactivity,
                    StepInfo& info) {
  double reward = end.cube_reward;
  inactivity = info.cubes > 0 ? 0 : inactivity + 1;
  info.nonmovement = end.completed_segments_m < kNonmovementDistance_m && std::abs(end.turn_rad) < kNonmovementTurn_rad;
  if (info.collision) reward -= config.collision_penalty;
  if (info.nonmovement) reward -= config.nonmovement_penalty;
  const bool cleared = end.remaining_cubes == 0;
  info.done = cleared || inactivity >= config.inactivity_cutoff;
  info.truncated = info.done && !cleared;
  info.reward = reward;
  info.distance_m = end.distance_m;
  info.ministeps = end.completed_segments_m / config.ministep_size;
  info.inactivity = inactivity;
  info.cumulative_cubes = previous.cumulative_cubes + info.cubes;
  info.cumulative_distance_m = previous.cumulative_distance_m + end.distance_m;
  info.cumulative_reward = previous.cumulative_reward + reward;
}

}  // namespace sam::sim
