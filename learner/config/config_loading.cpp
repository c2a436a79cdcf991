#include "learner/config/config_loading.h"

namespace sam::learner {

LearnerConfig LoadConfig(const ConfigSources& sources) {
  LearnerConfig config = PresetLearnerConfig(sources.env_name.empty() ? "SmallEmpty" : sources.env_name);
  if (!sources.config_path.empty()) ApplyYamlFile(config, sources.config_path);
  ApplyOverrides(config, sources.overrides);
  Validate(config);
  return config;
}

}  // namespace sam::learner
