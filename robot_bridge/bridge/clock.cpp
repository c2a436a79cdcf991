#include "robot_bridge/bridge/clock.h"

#include <chrono>
#include <thread>

namespace sam::bridge {

namespace {

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

SystemClock::SystemClock() : origin_s_(SteadySeconds()) {}

double SystemClock::now_s() const { return SteadySeconds() - origin_s_; }

void SystemClock::SleepFor(double duration_s) {
  if (duration_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(duration_s));
}

SimulatedClock::SimulatedClock(double start_s) : now_s_(start_s) {}

double SimulatedClock::now_s() const {
  std::lock_guard lock(mutex_);
  return now_s_;
}

std::unique_ptr<Clock> SimulatedClock::ClockForOneStation() const { return std::make_unique<SimulatedClock>(now_s()); }

void SimulatedClock::SleepFor(double duration_s) {
  if (duration_s <= 0.0) return;
  std::lock_guard lock(mutex_);
  now_s_ += duration_s;
}

}  // namespace sam::bridge
