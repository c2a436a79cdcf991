// The simulated clock moves only by sleeping, at once; the system clock follows wall time; a
// station beside others gets its own simulated timeline, and shares wall time.
#include <gtest/gtest.h>

#include "robot_bridge/bridge/clock.h"

namespace sam::bridge {
namespace {

TEST(Clock, SimulatedTimeMovesOnlyWhenSomeoneSleeps) {
  SimulatedClock clock(5.0);
  EXPECT_DOUBLE_EQ(clock.now_s(), 5.0);
  clock.SleepFor(3600.0);  // returns at once: were it to wait, the test would time out
  EXPECT_DOUBLE_EQ(clock.now_s(), 3605.0);
  clock.SleepFor(-1.0);
  EXPECT_DOUBLE_EQ(clock.now_s(), 3605.0);
}

TEST(Clock, SystemTimeFollowsTheWall) {
  SystemClock clock;
  const double before_s = clock.now_s();
  EXPECT_GE(before_s, 0.0);
  clock.SleepFor(0.05);
  EXPECT_GE(clock.now_s() - before_s, 0.05)
      << "a sleep returns no earlier than asked (how much later is the machine's)";
}

TEST(Clock, EachStationGetsItsOwnSimulatedTimeAndSharesWallTime) {
  SimulatedClock shared(10.0);
  std::unique_ptr<Clock> first = shared.ClockForOneStation();
  std::unique_ptr<Clock> second = shared.ClockForOneStation();
  ASSERT_NE(first, nullptr);
  ASSERT_NE(second, nullptr);
  EXPECT_DOUBLE_EQ(first->now_s(), 10.0);
  first->SleepFor(2.0);
  EXPECT_DOUBLE_EQ(first->now_s(), 12.0);
  EXPECT_DOUBLE_EQ(second->now_s(), 10.0) << "one station's sleep moved another's time";
  EXPECT_DOUBLE_EQ(shared.now_s(), 10.0);
  EXPECT_EQ(SystemClock().ClockForOneStation(), nullptr);
}

}  // namespace
}  // namespace sam::bridge
