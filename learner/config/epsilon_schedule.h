// Exploration schedule of the authors' train.py: epsilon is 1 until learning starts,
// then falls linearly to final_exploration over exploration_timesteps transitions.
#pragma once

#include <algorithm>
#include <cstdint>

namespace sam::learner {

inline double ExplorationEpsilon(std::int64_t timestep, int learning_starts, int exploration_timesteps,
                                 double final_exploration) {
  if (exploration_timesteps <= 0) return final_exploration;
  const double progress =
      std::min(static_cast<double>(std::max<std::int64_t>(timestep - learning_starts, 0)) / exploration_timesteps, 1.0);
  return 1.0 - progress * (1.0 - final_exploration);
}

}  // namespace sam::learner
