// A small untrained dense-action-map network (the learner's "small" shape, seeded) exported as
// TorchScript: the model of the viewer's tests.
#pragma once

#include <string>

namespace sam::viewer {

// Writes the policy to `path` (overwriting it).
void WriteTinyPolicy(const std::string& path);

}  // namespace sam::viewer
