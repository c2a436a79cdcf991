// The end of every step, simulated or mirrored from a real robot's: the collision and
// non-movement penalties, the inactivity count, done / truncated, and the running totals.
#pragma once

#include "server/sim/config.h"
#include "server/sim/environment_interface.h"

namespace sam::sim {

struct StepEnd {
  double cube_reward = 0.0;  // delivered cubes and partial rewards, before the penalties
  double distance_m = 0.0;   // driven this step
  // What the non-movement test and the discount (ministeps) count: the authors credit a segment
  // only once the robot stopped at its end, so a segment that a collision or the step limit cut
  // short counts nothing.
  double completed_segments_m = 0.0;
  double turn_rad = 0.0;    // heading change over the step
  int remaining_cubes = 0;  // still in play after it
};

// Fills `info` (whose cubes, collision and steps are set) from `end` and the previous step's
// `previous`; counts `inactivity` (steps in a row without a delivered cube) on.
void FinishStepInfo(const EnvConfig& config, const StepInfo& previous, const StepEnd& end, int& inactivity,
                    StepInfo& info);

}  // namespace sam::sim
