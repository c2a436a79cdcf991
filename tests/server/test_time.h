// Time for tests of code that waits out delays and timeouts: a clock that moves only when the
// test moves it (give now() where the code takes a sam::SteadyNow), and a wait for a condition
// that another thread makes true, bounded by a count of polls rather than a wall-time window.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

#include "server/concurrency/steady_now.h"

namespace sam::testing {

class TestTime {
 public:
  SteadyNow now() {
    return [this] { return SteadyClock::time_point(std::chrono::milliseconds(elapsed_ms_.load())); };
  }
  void Advance(std::chrono::milliseconds duration) { elapsed_ms_ += duration.count(); }

 private:
  std::atomic<std::int64_t> elapsed_ms_{0};
};

// True once `condition` holds; false if it still does not after `polls` polls a few ms apart
// (what another thread does next, not how long it takes, is under test).
inline bool PollUntil(const std::function<bool()>& condition, int polls = 4000) {
  for (int i = 0; i < polls; ++i) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return condition();
}

}  // namespace sam::testing
