#include "robot_bridge/robots/drive_failure_streak.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace sam::bridge {
namespace {

TEST(DriveFailureStreakTest, FailuresAreToleratedUntilTheFirstOneStartedTheToleranceAgo) {
  DriveFailureStreak streak(1.0);
  EXPECT_TRUE(streak.RecordFailure(10.0, 10.25));
  EXPECT_TRUE(streak.RecordFailure(10.3, 10.55));
  EXPECT_TRUE(streak.RecordFailure(10.6, 10.99));
  EXPECT_DOUBLE_EQ(streak.duration_s(10.99), 0.99);
  EXPECT_FALSE(streak.RecordFailure(11.0, 11.25));
  EXPECT_EQ(streak.failures(), 4);
}

TEST(DriveFailureStreakTest, EndingAStreakCountsItAndStartsAfresh) {
  DriveFailureStreak streak(1.0);
  EXPECT_EQ(streak.End(), 0);
  streak.RecordFailure(0.0, 0.5);
  streak.RecordFailure(0.5, 0.9);
  EXPECT_EQ(streak.End(), 2);
  EXPECT_EQ(streak.failures(), 0);
  EXPECT_DOUBLE_EQ(streak.duration_s(5.0), 0.0);
  EXPECT_TRUE(streak.RecordFailure(5.0, 5.5));  // measured from its own first failure
}

TEST(DriveFailureStreakTest, AZeroToleranceFailsAtTheFirstFailureAndABadOneIsRefused) {
  DriveFailureStreak none(0.0);
  EXPECT_FALSE(none.RecordFailure(1.0, 1.0));
  EXPECT_THROW(DriveFailureStreak(-0.1), std::invalid_argument);
  EXPECT_THROW(DriveFailureStreak(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

}  // namespace
}  // namespace sam::bridge
