// Time for the bridge: everything that waits or measures time asks a Clock, so the fake world
// can run on a simulated clock as fast as the machine allows and a real station on the system's.
#pragma once

#include <memory>
#include <mutex>

namespace sam::bridge {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now_s() const = 0;
  // Returns after `duration_s` of this clock's time (at once for duration_s <= 0).
  virtual void SleepFor(double duration_s) = 0;
  // A clock for one of several stations run side by side. Null (the default): share this one, as
  // wall time is one for all. A simulated clock gives each station its own, starting at its now,
  // so that one station's sleeps do not advance another's.
  virtual std::unique_ptr<Clock> ClockForOneStation() const { return nullptr; }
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
  std::unique_ptr<Clock> ClockForOneStation() const override;

 private:
  mutable std::mutex mutex_;
  double now_s_;
};

}  // namespace sam::bridge
