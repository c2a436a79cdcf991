// "Now" for code that waits out a delay or a timeout (reconnection backoff, idle instances): the
// steady clock in production, a test's own time in tests, so that no test sleeps to see a
// deadline pass.
#pragma once

#include <chrono>
#include <functional>

namespace sam {

using SteadyClock = std::chrono::steady_clock;
using SteadyNow = std::function<SteadyClock::time_point()>;

}  // namespace sam
