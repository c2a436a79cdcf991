#include "learner/q_networks/q_function.h"

#include <cassert>

namespace sam::learner {

int Argmax(const float* values, int n) {
  assert(n > 0);
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (values[i] > values[best]) best = i;
  }
  return best;
}

}  // namespace sam::learner
