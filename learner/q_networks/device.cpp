#include "learner/q_networks/device.h"

#include <torch/cuda.h>

#include <stdexcept>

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

}  // namespace sam::learner
