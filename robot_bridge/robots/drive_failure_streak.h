// Wheel commands that failed in a row (a slow Wi-Fi packet, the robot refreshing its tokens),
// taken as transient while the streak is younger than a bound; past it the robot is taken as out
// of reach. The times are the caller's clock, in seconds.
#pragma once

namespace sam::bridge {

class DriveFailureStreak {
 public:
  // Throws std::invalid_argument for a negative or non-finite `tolerance_s`.
  explicit DriveFailureStreak(double tolerance_s);

  // A call that started at `started_s` failed at `now_s`. Returns true while the streak is
  // tolerated: its first failed call started less than tolerance_s before `now_s`.
  bool RecordFailure(double started_s, double now_s);
  // A call got through (or the streak was reported): returns how many had failed in a row.
  int End();

  int failures() const { return failures_; }
  // Since the streak's first failed call started; 0 without a streak.
  double duration_s(double now_s) const { return failures_ == 0 ? 0.0 : now_s - first_started_s_; }
  double tolerance_s() const { return tolerance_s_; }

 private:
  const double tolerance_s_;
  int failures_ = 0;
  double first_started_s_ = 0.0;
};

}  // namespace sam::bridge
