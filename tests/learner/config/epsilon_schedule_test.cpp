// The exploration schedule: random steps, then a linear decay to the final epsilon.
#include "learner/config/epsilon_schedule.h"

#include <gtest/gtest.h>

namespace sam::learner {
namespace {

TEST(ExplorationEpsilon, PaperScheduleAtKnownSteps) {
  // 1000 random steps, then 1.0 -> 0.01 linearly over 6000 transitions.
  EXPECT_DOUBLE_EQ(ExplorationEpsilon(0, 1000, 6000, 0.01), 1.0);
  EXPECT_DOUBLE_EQ(ExplorationEpsilon(1000, 1000, 6000, 0.01), 1.0);
  EXPECT_DOUBLE_EQ(ExplorationEpsilon(4000, 1000, 6000, 0.01), 1.0 - 0.5 * 0.99);
  EXPECT_NEAR(ExplorationEpsilon(7000, 1000, 6000, 0.01), 0.01, 1e-12);
  EXPECT_NEAR(ExplorationEpsilon(60000, 1000, 6000, 0.01), 0.01, 1e-12);
  EXPECT_NEAR(ExplorationEpsilon(1600, 1000, 6000, 0.01), 1.0 - 0.1 * 0.99, 1e-12);
  EXPECT_DOUBLE_EQ(ExplorationEpsilon(5, 0, 0, 0.05), 0.05);
}

}  // namespace
}  // namespace sam::learner
