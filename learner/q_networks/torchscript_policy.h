// A policy exported as TorchScript (policy.pt): loads with torch::jit::load and answers Q values.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "learner/q_networks/named_parameter.h"
#include "learner/q_networks/q_function.h"

namespace sam::learner {

class TorchScriptPolicy : public QFunction {
 public:
  // `device`: "cpu", "cuda" or "auto". Throws std::runtime_error naming the path if the file
  // cannot be loaded.
  TorchScriptPolicy(const std::string& path, int channels, int height, int width, const std::string& device = "auto");
  ~TorchScriptPolicy() override;
  std::vector<float> QValues(const float* states, int count) override;
  int num_actions() const override { return num_actions_; }
  // The module's parameters in its order, named as in the file ("encoder1_down_weight").
  std::vector<NamedParameter> Parameters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
  int channels_, height_, width_;
  int num_actions_ = 0;
};

}  // namespace sam::learner
