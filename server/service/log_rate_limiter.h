// Keeps a flood of failing calls from flooding the log: per key (the RPC and status code of a
// failed call), at most `burst` lines per `window`; the lines held back are counted and the
// next line let through says how many there were.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace sam::service {

class LogRateLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  LogRateLimiter(int burst, Clock::duration window, std::size_t max_keys = 1024);

  struct Decision {
    bool log = false;
    std::uint64_t suppressed_before = 0;  // lines of this key held back since the last one logged
  };
  // Thread-safe.
  Decision Check(const std::string& key, Clock::time_point now = Clock::now());

 private:
  struct Window {
    Clock::time_point start;
    int logged = 0;
    std::uint64_t suppressed = 0;
  };

  const int burst_;
  const Clock::duration window_;
  const std::size_t max_keys_;
  std::mutex mutex_;
  std::map<std::string, Window> windows_;
};

}  // namespace sam::service
