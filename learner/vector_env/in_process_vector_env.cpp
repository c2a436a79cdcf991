// In-process instances: one sim::Environment per slot.
#include "learner/vector_env/vector_env.h"

namespace sam::learner {

std::unique_ptr<VectorEnv> MakeInProcessVectorEnv(const sim::EnvConfig& config, int count) {
  return std::make_unique<VectorEnv>(
      count, [&config](int) { return std::make_unique<sim::Environment>(config); },
      std::to_string(count) + " in-process instance(s)");
}

}  // namespace sam::learner
