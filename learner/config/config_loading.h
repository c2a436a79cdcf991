// Builds a run's LearnerConfig the way both command-line tools do: a preset environment, then
// an experiment file, then --set overrides, then validation.
#pragma once

#include <string>
#include <vector>

#include "learner/config/learner_config.h"

namespace sam::learner {

struct ConfigSources {
  std::string env_name;                // preset ("SmallEmpty", ...); empty = SmallEmpty
  std::string config_path;             // experiment YAML; empty = none
  std::vector<std::string> overrides;  // "key=value"
};

LearnerConfig LoadConfig(const ConfigSources& sources);  // throws LearnerConfigError

}  // namespace sam::learner
