#include "robot_bridge/robots/drive_failure_streak.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sam::bridge {

DriveFailureStreak::DriveFailureStreak(double tolerance_s) : tolerance_s_(tolerance_s) {
  if (!std::isfinite(tolerance_s) || tolerance_s < 0.0) {
    throw std::invalid_argument("the tolerance of failed wheel commands must be a finite number of seconds >= 0, got " +
                                std::to_string(tolerance_s));
  }
}

bool DriveFailureStreak::RecordFailure(double started_s, double now_s) {
  if (failures_ == 0) first_started_s_ = started_s;
  ++failures_;
  return duration_s(now_s) < tolerance_s_;
}

int DriveFailureStreak::End() {
  const int failures = failures_;
  failures_ = 0;
  return failures;
}

}  // namespace sam::bridge
