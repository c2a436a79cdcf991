// Anything that maps a batch of observations to Q values: the learner's online network or a
// TorchScript policy file. No LibTorch types here.
#pragma once

#include <vector>

namespace sam::learner {

class QFunction {
 public:
  virtual ~QFunction() = default;
  // `states`: count observations, float32 N-C-H-W. Returns count * num_actions() Q values.
  virtual std::vector<float> QValues(const float* states, int count) = 0;
  virtual int num_actions() const = 0;
};

// Index of the largest of values[0..n) (the first on ties).
int Argmax(const float* values, int n);

}  // namespace sam::learner
