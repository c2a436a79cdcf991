// A differential-drive robot in simulation, as a RobotDriver: its commands take effect after a
// latency, its wheels follow them within an acceleration limit, with seeded noise on the wheel
// speeds, and its plant moves it when time is advanced (Advance), so that it runs on any clock.
#pragma once

#include <deque>
#include <mutex>

#include "robot_bridge/fake_world/diff_drive_plant.h"
#include "robot_bridge/robots/robot_config.h"
#include "robot_bridge/robots/robot_driver.h"
#include "server/sim/random.h"

namespace sam::bridge {

class SimulatedDiffDriveRobot : public RobotDriver {
 public:
  // `plant` must outlive the robot.
  SimulatedDiffDriveRobot(std::string name, const RobotLimits& limits, const SimulatedRobotOptions& options,
                          DiffDrivePlant& plant);
  // From a station's robot config (driver: simulated).
  SimulatedDiffDriveRobot(const RobotConfig& config, DiffDrivePlant& plant);

  // Lets `dt_s` pass: due commands take effect, the wheels accelerate towards them, the plant moves.
  void Advance(double dt_s);

  sim::Pose2 pose() const { return plant_.pose(); }
  // The speeds the wheels turn at now (noise included); the robot's own clock.
  WheelSpeeds wheel_speeds() const;
  double time_s() const;

 protected:
  void SendWheelSpeeds(const WheelSpeeds& speeds) override;
  void SendStop() override;

 private:
  struct Command {
    double effective_s;
    WheelSpeeds speeds;
  };
  double Gaussian();
  WheelSpeeds NoisyWheels() const;  // with mutex_ held

  const SimulatedRobotOptions options_;
  DiffDrivePlant& plant_;
  mutable std::mutex mutex_;
  double time_s_ = 0.0;
  std::deque<Command> pending_;
  WheelSpeeds target_;  // the command in effect
  WheelSpeeds wheels_;  // without noise
  WheelSpeeds noise_;
  double next_noise_s_ = 0.0;
  sim::Random random_;
};

}  // namespace sam::bridge
