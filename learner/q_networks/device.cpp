#include "learner/q_networks/device.h"

#include <malloc.h>
#include <torch/cuda.h>
#include <torch/utils.h>

#include <stdexcept>
#include <string>

namespace sam::learner {

torch::Device ResolveDevice(const std::string& name) {
  if (name == "cpu") return torch::Device(torch::kCPU);
  if (name == "cuda") {
    if (!torch::cuda::is_available()) {
      throw std::runtime_error("--device cuda: this LibTorch build has no CUDA or no GPU is present");
    }
    return torch::Device(torch::kCUDA);
  }
  if (name == "auto") return torch::cuda::is_available() ? torch::Device(torch::kCUDA) : torch::Device(torch::kCPU);
  throw std::invalid_argument("unknown device '" + name + "' (allowed: auto, cpu, cuda)");
}

void SetComputeThreads(int threads) {
  if (threads < 0)
    throw std::invalid_argument("--threads " + std::to_string(threads) + ": give 0 (one per core) or more");
  if (threads > 0) torch::set_num_threads(threads);
}

void KeepFreedTensorMemory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum; setting it also stops its adjustment
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
}

}  // namespace sam::learner
