// Picks the LibTorch device: "cpu", "cuda" (fails if unavailable) or "auto" (CUDA when present),
// the CPU threads LibTorch computes with, and how the process's heap keeps tensor memory.
#pragma once

#include <torch/types.h>

#include <string>

namespace sam::learner {
torch::Device ResolveDevice(const std::string& name);
// LibTorch's intra-op threads; 0 keeps its default (one per core). On a machine whose cores are
// busy with other work, one thread is much faster than two that wait for each other.
void SetComputeThreads(int threads);
// glibc hands a freed block above its mmap threshold back to the kernel, and trims the heap's top,
// so each training step's activations (megabytes each) were page-faulted and zeroed anew: a third
// of a `unet` step's CPU time in the kernel. This keeps freed memory in the heap (blocks up to
// 32 MiB from the heap, up to 1 GiB free before a trim) for every later step to reuse.
void KeepFreedTensorMemory();
}  // namespace sam::learner
