// The picture people look at: the state (overhead map, robot, distance channel as RGB) beside
// the Q-value map drawn in the jet colour map over the overhead channel, the chosen pixel ringed.
#pragma once

#include <string>
#include <vector>

#include "server/sim/environment.h"

namespace sam::learner {

struct Picture {
  int height = 0;
  int width = 0;
  int channels = 3;
  std::vector<unsigned char> png;
};

// q_values: height*width values of a dense action map. `scale`: pixels per map pixel.
Picture StateAndQMapPicture(const sim::Observation& state, const std::vector<float>& q_values, int chosen_action,
                            int scale = 3);
void WritePicture(const Picture& picture, const std::string& path);

}  // namespace sam::learner
