// What a robot may be commanded to do, from the robot section of the bridge config.
#pragma once

namespace sam::bridge {

struct RobotLimits {
  double max_wheel_speed_m_per_s = 0.15;         // each wheel, forwards or backwards
  double max_turn_rate_rad_per_s = 2.0;          // turning in place or while driving
  double max_wheel_acceleration_m_per_s2 = 1.0;  // each wheel
  double track_width_m = 0.06;                   // between the wheel (tread) centres
};

}  // namespace sam::bridge
