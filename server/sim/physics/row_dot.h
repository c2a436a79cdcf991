// The dot product of a solver row's entries, summed as Bullet sums them.
#pragma once

#include <LinearMath/btScalar.h>

namespace sam::sim::physics {

// The sum of a[i] * b[i] over a row's n entries, from +0 in index order, as Bullet sums a row's
// dot products (no reassociation: the same bits).
inline btScalar RowDot(const btScalar* a, const btScalar* b, int n) {
  btScalar sum = 0;
  for (int i = 0; i < n; ++i) sum += a[i] * b[i];
  return sum;
}

}  // namespace sam::sim::physics
