// Picks the LibTorch device: "cpu", "cuda" (fails if unavailable) or "auto" (CUDA when present).
#pragma once

#include <torch/types.h>

#include <string>

namespace sam::learner {
torch::Device ResolveDevice(const std::string& name);
}  // namespace sam::learner
