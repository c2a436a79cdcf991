// How much of a Q-network's convolutions is left: the share of convolution weights whose magnitude
// is below a threshold. A freshly initialised network has about 1% of them below 1e-3; Adam with
// coupled L2 weight decay drove 53-76% of them there in our SmallEmpty runs (docs/RESULTS.md), a
// network pruned to a fraction of its width without any error to show for it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "learner/q_networks/named_parameter.h"

namespace sam::learner {

constexpr double kNearZeroWeight = 1e-3;

struct TensorWeightHealth {
  std::string name;
  std::int64_t weights = 0;
  double share_near_zero = 0.0;
};

struct WeightHealth {
  double threshold = kNearZeroWeight;
  std::int64_t convolution_weights = 0;     // over every 4-D tensor; biases and fully connected layers are left out
  double share_near_zero = 0.0;             // of convolution_weights, |w| < threshold
  std::vector<TensorWeightHealth> tensors;  // the 4-D tensors, in the order given
};

WeightHealth MeasureWeightHealth(const std::vector<NamedParameter>& parameters, double threshold = kNearZeroWeight);

}  // namespace sam::learner
