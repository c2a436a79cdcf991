// One interface to every robot the bridge drives: wheel speeds in, a stop with its cause.
#pragma once

#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "robot_bridge/robots/robot_limits.h"

namespace sam::bridge {

// The robot cannot be driven: no connection, control not granted or lost. Names the robot and why.
class RobotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WheelSpeeds {
  double left_m_per_s = 0.0;
  double right_m_per_s = 0.0;
  bool operator==(const WheelSpeeds&) const = default;
};

// Each wheel speed clamped to +-max_wheel_speed_m_per_s (a non-finite speed becomes 0).
WheelSpeeds ClampWheelSpeeds(const RobotLimits& limits, double left_m_per_s, double right_m_per_s);

// Thread-safe: a safety stop may come from another thread than the control loop. Stop latches:
// until Resume(), SetWheelSpeeds sends nothing and returns false, so a control loop that has not
// yet seen the stop cannot start the wheels again.
class RobotDriver {
 public:
  RobotDriver(std::string name, const RobotLimits& limits);
  virtual ~RobotDriver() = default;
  RobotDriver(const RobotDriver&) = delete;
  RobotDriver& operator=(const RobotDriver&) = delete;

  const std::string& name() const { return name_; }
  const RobotLimits& limits() const { return limits_; }

  // Sends the clamped speeds (positive = forwards) and returns true; false while stopped.
  // Throws RobotError when the robot cannot be driven (see Fault()).
  bool SetWheelSpeeds(double left_m_per_s, double right_m_per_s);
  // Stops the wheels and logs the cause (warn level, with the robot's name). Never throws: a stop
  // that cannot reach the robot is logged as an error.
  void Stop(const std::string& cause);
  // Lets SetWheelSpeeds drive again after a Stop.
  void Resume();
  bool stopped() const;

  // Why the robot cannot be driven now (connection or control lost), or nothing when it can.
  virtual std::optional<std::string> Fault() const { return std::nullopt; }

 protected:
  // Called with the lock held and speeds already clamped.
  virtual void SendWheelSpeeds(const WheelSpeeds& speeds) = 0;
  virtual void SendStop() = 0;

 private:
  const std::string name_;
  const RobotLimits limits_;
  mutable std::mutex mutex_;
  bool stopped_ = false;
};

}  // namespace sam::bridge
