#include "robot_bridge/robots/robot_driver.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include <spdlog/spdlog.h>

namespace sam::bridge {

namespace {
double ClampSpeed(double speed_m_per_s, double max_m_per_s) {
  if (!std::isfinite(speed_m_per_s)) return 0.0;
  return std::clamp(speed_m_per_s, -max_m_per_s, max_m_per_s);
}
}  // namespace

WheelSpeeds ClampWheelSpeeds(const RobotLimits& limits, double left_m_per_s, double right_m_per_s) {
  return {ClampSpeed(left_m_per_s, limits.max_wheel_speed_m_per_s),
          ClampSpeed(right_m_per_s, limits.max_wheel_speed_m_per_s)};
}

RobotDriver::RobotDriver(std::string name, const RobotLimits& limits) : name_(std::move(name)), limits_(limits) {}

bool RobotDriver::SetWheelSpeeds(double left_m_per_s, double right_m_per_s) {
  std::lock_guard lock(mutex_);
  if (stopped_) return false;
  SendWheelSpeeds(ClampWheelSpeeds(limits_, left_m_per_s, right_m_per_s));
  return true;
}

void RobotDriver::Stop(const std::string& cause) {
  std::lock_guard lock(mutex_);
  stopped_ = true;
  spdlog::warn("robot '{}': stopping the wheels: {}", name_, cause);
  try {
    SendStop();
  } catch (const std::exception& error) {
    spdlog::error("robot '{}': the stop ({}) could not be sent: {}", name_, cause, error.what());
  }
}

void RobotDriver::Resume() {
  std::lock_guard lock(mutex_);
  stopped_ = false;
}

bool RobotDriver::stopped() const {
  std::lock_guard lock(mutex_);
  return stopped_;
}

}  // namespace sam::bridge
