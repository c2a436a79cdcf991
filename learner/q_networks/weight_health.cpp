#include "learner/q_networks/weight_health.h"

#include <cmath>

namespace sam::learner {

WeightHealth MeasureWeightHealth(const std::vector<NamedParameter>& parameters, double threshold) {
  WeightHealth health;
  health.threshold = threshold;
  std::int64_t near_zero_total = 0;
  for (const NamedParameter& parameter : parameters) {
    if (parameter.shape.size() != 4) continue;
    std::int64_t near_zero = 0;
    for (float value : parameter.values) near_zero += std::abs(value) < threshold;
    const auto weights = static_cast<std::int64_t>(parameter.values.size());
    health.tensors.push_back(
        {parameter.name, weights, weights > 0 ? static_cast<double>(near_zero) / static_cast<double>(weights) : 0.0});
    health.convolution_weights += weights;
    near_zero_total += near_zero;
  }
  if (health.convolution_weights > 0) {
    health.share_near_zero = static_cast<double>(near_zero_total) / static_cast<double>(health.convolution_weights);
  }
  return health;
}

}  // namespace sam::learner
