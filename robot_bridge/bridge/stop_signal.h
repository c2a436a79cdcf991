// The stop of one bridge instance: raised (with its cause) by a safety stop from any thread,
// read by the Reset/Step logic between control ticks, cleared before each call the service
// lets through. A draining server's abandon flag counts as raised too.
#pragma once

#include <atomic>
#include <mutex>
#include <string>

namespace sam::bridge {

class StopSignal {
 public:
  // `abandon_flag` (may be null) is the server's; it must outlive the signal.
  explicit StopSignal(const std::atomic<bool>* abandon_flag = nullptr) : abandon_flag_(abandon_flag) {}

  void Raise(const std::string& cause);
  void Clear();
  bool raised() const;
  std::string cause() const;  // the last Raise's cause, "server abandoned the call", or ""

 private:
  const std::atomic<bool>* abandon_flag_;
  std::atomic<bool> raised_{false};
  mutable std::mutex mutex_;
  std::string cause_;  // guarded by mutex_
};

}  // namespace sam::bridge
