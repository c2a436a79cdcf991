#include "server/service/log_rate_limiter.h"

#include <stdexcept>

namespace sam::service {

LogRateLimiter::LogRateLimiter(int burst, Clock::duration window, std::size_t max_keys)
    : burst_(burst), window_(window), max_keys_(max_keys) {
  if (burst < 1) throw std::invalid_argument("LogRateLimiter: burst must be >= 1; got " + std::to_string(burst));
  if (max_keys < 1) throw std::invalid_argument("LogRateLimiter: max_keys must be >= 1");
}

LogRateLimiter::Decision LogRateLimiter::Check(const std::string& key, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  auto found = windows_.find(key);
  if (found == windows_.end()) {
    // Forget the windows that have ended; if every key is still active, new keys share one slot.
    if (windows_.size() >= max_keys_) {
      std::erase_if(windows_, [&](const auto& entry) { return now - entry.second.start >= window_; });
    }
    const std::string slot = windows_.size() >= max_keys_ ? std::string("(other keys)") : key;
    found = windows_.find(slot);
    if (found == windows_.end()) found = windows_.emplace(slot, Window{now, 0, 0}).first;
  }
  Window& window = found->second;
  if (now - window.start >= window_) {
    window.start = now;
    window.logged = 0;
  }
  if (window.logged >= burst_) {
    ++window.suppressed;
    return {false, 0};
  }
  ++window.logged;
  const Decision decision{true, window.suppressed};
  window.suppressed = 0;
  return decision;
}

}  // namespace sam::service
