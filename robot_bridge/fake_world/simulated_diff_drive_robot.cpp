#include "robot_bridge/fake_world/simulated_diff_drive_robot.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace sam::bridge {

namespace {

constexpr double kNoiseInterval_s = 0.01;

double Approach(double value, double target, double max_change) {
  return value + std::clamp(target - value, -max_change, max_change);
}

}  // namespace

SimulatedDiffDriveRobot::SimulatedDiffDriveRobot(std::string name, const RobotLimits& limits,
                                                 const SimulatedRobotOptions& options, DiffDrivePlant& plant)
    : RobotDriver(std::move(name), limits), options_(options), plant_(plant), random_(options.seed) {}

SimulatedDiffDriveRobot::SimulatedDiffDriveRobot(const RobotConfig& config, DiffDrivePlant& plant)
    : SimulatedDiffDriveRobot(config.name, config.limits, config.simulated, plant) {}

void SimulatedDiffDriveRobot::SendWheelSpeeds(const WheelSpeeds& speeds) {
  std::lock_guard lock(mutex_);
  pending_.push_back({time_s_ + options_.command_latency_s, speeds});
}

void SimulatedDiffDriveRobot::SendStop() { SendWheelSpeeds({}); }

double SimulatedDiffDriveRobot::Gaussian() {
  // Box-Muller from the project's seeded uniform draws.
  const double u1 = random_.Uniform(0.0, 1.0);
  const double u2 = random_.Uniform(0.0, 1.0);
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

void SimulatedDiffDriveRobot::Advance(double dt_s) {
  assert(dt_s >= 0);
  std::lock_guard lock(mutex_);
  const double end_s = time_s_ + dt_s;
  const double substep_s = plant_.step_s();
  assert(substep_s > 0);
  while (time_s_ < end_s) {
    const bool last_step = end_s - time_s_ <= substep_s;
    const double step_s = last_step ? end_s - time_s_ : substep_s;
    while (!pending_.empty() && pending_.front().effective_s <= time_s_ + 1e-12) {
      target_ = pending_.front().speeds;
      pending_.pop_front();
    }
    if (time_s_ >= next_noise_s_) {
      noise_ = {options_.wheel_speed_noise_m_per_s * Gaussian(), options_.wheel_speed_noise_m_per_s * Gaussian()};
      next_noise_s_ = time_s_ + kNoiseInterval_s;
    }
    // The mean speed over the substep (exact for the linear ramp of an acceleration limit).
    const WheelSpeeds before = NoisyWheels();
    const double max_change = limits().max_wheel_acceleration_m_per_s2 * step_s;
    wheels_.left_m_per_s = Approach(wheels_.left_m_per_s, target_.left_m_per_s, max_change);
    wheels_.right_m_per_s = Approach(wheels_.right_m_per_s, target_.right_m_per_s, max_change);
    const WheelSpeeds after = NoisyWheels();
    const double left = (before.left_m_per_s + after.left_m_per_s) / 2;
    const double right = (before.right_m_per_s + after.right_m_per_s) / 2;
    plant_.Drive((left + right) / 2, (right - left) / limits().track_width_m, step_s);
    time_s_ = last_step ? end_s : time_s_ + step_s;
  }
}

WheelSpeeds SimulatedDiffDriveRobot::NoisyWheels() const {
  // A wheel at rest does not slip: the noise is that of a turning wheel.
  return {wheels_.left_m_per_s == 0.0 ? 0.0 : wheels_.left_m_per_s + noise_.left_m_per_s,
          wheels_.right_m_per_s == 0.0 ? 0.0 : wheels_.right_m_per_s + noise_.right_m_per_s};
}

WheelSpeeds SimulatedDiffDriveRobot::wheel_speeds() const {
  std::lock_guard lock(mutex_);
  return NoisyWheels();
}

double SimulatedDiffDriveRobot::time_s() const {
  std::lock_guard lock(mutex_);
  return time_s_;
}

}  // namespace sam::bridge
