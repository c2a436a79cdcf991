// Time for the bridge: everything that waits or measures time asks a Clock, so the fake world
// can run on a simulated clock as fast as the machine allows and a real station on the system's.
#pragma once

#include <mutex>

namespace sam::bridge {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now_s() const = 0;
  // Returns after `duration_s` of this clock's time (at once for duration_s <= 0).
  virtual void SleepFor(double duration_s) = 0;
};

// Monotonic wall time (std::chrono::steady_clock), in seconds since the clock was made.
class SystemClock final : public Clock {
 public:
  SystemClock();
  double now_s() const override;
  void SleepFor(double duration_s) override;

 private:
  double origin_s_;
};

// Time that moves only when someone sleeps: SleepFor advances it by the duration and returns at
// once. Thread-safe; several sleepers each advance it (the fake world has one control loop).
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(double start_s = 0.0);
  double now_s() const override;
  void SleepFor(double duration_s) override;

 private:
  mutable std::mutex mutex_;
  double now_s_;
};

}  // namespace sam::bridge
