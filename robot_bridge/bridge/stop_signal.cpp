#include "robot_bridge/bridge/stop_signal.h"

namespace sam::bridge {

void StopSignal::Raise(const std::string& cause) {
  std::lock_guard lock(mutex_);
  cause_ = cause;
  raised_.store(true);
}

void StopSignal::Clear() {
  std::lock_guard lock(mutex_);
  cause_.clear();
  raised_.store(false);
}

bool StopSignal::raised() const { return raised_.load() || (abandon_flag_ != nullptr && abandon_flag_->load()); }

std::string StopSignal::cause() const {
  std::lock_guard lock(mutex_);
  if (raised_.load()) return cause_;
  if (abandon_flag_ != nullptr && abandon_flag_->load()) return "server abandoned the call";
  return "";
}

}  // namespace sam::bridge
