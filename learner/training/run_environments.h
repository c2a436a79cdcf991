// What a run trains on, kept in <run>/environments.json (the instances or servers, the TLS
// settings and a --call-timeout, never the token itself), so that --resume trains on the same
// environments.
#pragma once

#include <filesystem>
#include <string>

#include "learner/training/trainer.h"

namespace sam::learner {

inline constexpr const char* kEnvironmentsFile = "environments.json";

std::string EnvironmentsToJson(const TrainerOptions& options);

// On resume, unless told otherwise: the environments the run was started with, with the token
// and any TLS setting or call timeout given now (else the run's). A missing file is warned about and leaves `options`
// as given; throws std::runtime_error naming the file when it is malformed, or when the run's servers need a token and
// none is given.
void UseRunEnvironments(const std::filesystem::path& file, TrainerOptions& options);

}  // namespace sam::learner
