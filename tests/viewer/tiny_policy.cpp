#include "tests/viewer/tiny_policy.h"

#include "learner/config/network_shape.h"
#include "learner/q_networks/dqn_agent.h"

namespace sam::viewer {

void WriteTinyPolicy(const std::string& path) {
  learner::DqnSettings settings;
  settings.network = learner::MakeNetworkShape("small", learner::NetworkHead::kDenseActionMap, 4, 1);
  settings.device = "cpu";
  settings.init_seed = 3;
  learner::DqnAgent(settings).ExportPolicy(path);
}

}  // namespace sam::viewer
