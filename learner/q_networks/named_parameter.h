// One tensor of a network, copied to the CPU, as the agent and a loaded policy hand it out.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sam::learner {

// float32 values in row-major order.
struct NamedParameter {
  std::string name;  // as in the authors' state dicts: "resnet18.layer1.0.conv1.weight"
  std::vector<std::int64_t> shape;
  std::vector<float> values;
};

}  // namespace sam::learner
