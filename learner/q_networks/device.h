// Picks the LibTorch device: "cpu", "cuda" (fails if unavailable) or "auto" (CUDA when present),
// and the CPU threads LibTorch computes with.
#pragma once

#include <torch/types.h>

#include <string>

namespace sam::learner {
torch::Device ResolveDevice(const std::string& name);
// LibTorch's intra-op threads; 0 keeps its default (one per core). On a machine whose cores are
// busy with other work, one thread is much faster than two that wait for each other.
void SetComputeThreads(int threads);
}  // namespace sam::learner
