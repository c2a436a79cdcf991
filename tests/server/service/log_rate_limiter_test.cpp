// The log rate limiter: a burst per key and window, the count of lines held back, and a bounded
// number of keys.
#include <gtest/gtest.h>

#include "server/service/log_rate_limiter.h"

namespace sam::service {
namespace {

using Clock = LogRateLimiter::Clock;

TEST(LogRateLimiter, LetsABurstThroughThenCountsWhatItHoldsBack) {
  LogRateLimiter limiter(3, std::chrono::seconds(10));
  const Clock::time_point t0 = Clock::now();
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(limiter.Check("Step NOT_FOUND", t0).log);
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(limiter.Check("Step NOT_FOUND", t0 + std::chrono::seconds(1)).log);
  EXPECT_TRUE(limiter.Check("Reset NOT_FOUND", t0).log) << "keys are limited separately";
  const auto next_window = limiter.Check("Step NOT_FOUND", t0 + std::chrono::seconds(11));
  EXPECT_TRUE(next_window.log);
  EXPECT_EQ(next_window.suppressed_before, 5u) << "the next line says how many were held back";
  EXPECT_EQ(limiter.Check("Step NOT_FOUND", t0 + std::chrono::seconds(11)).suppressed_before, 0u);
}

TEST(LogRateLimiter, ManyDistinctKeysShareOneSlotInsteadOfGrowingWithoutBound) {
  LogRateLimiter limiter(1, std::chrono::seconds(10), 4);
  const Clock::time_point t0 = Clock::now();
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(limiter.Check("key" + std::to_string(k), t0).log);
  EXPECT_TRUE(limiter.Check("key-new-1", t0).log);   // the shared slot's first line
  EXPECT_FALSE(limiter.Check("key-new-2", t0).log);  // shares its budget
  EXPECT_TRUE(limiter.Check("key-new-3", t0 + std::chrono::seconds(11)).log) << "ended windows are forgotten";
}

TEST(LogRateLimiter, RefusesAnEmptyBurst) {
  EXPECT_THROW(LogRateLimiter(0, std::chrono::seconds(1)), std::invalid_argument);
}

}  // namespace
}  // namespace sam::service
