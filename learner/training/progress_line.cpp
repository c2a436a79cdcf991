#include "learner/training/progress_line.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace sam::learner {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = static_cast<long>(seconds);
  char text[32];
  std::snprintf(text, sizeof(text), "%ldh%02ldm%02lds", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

ProgressLine::ProgressLine(const LearnerConfig& config)
    : learning_starts_(config.learning_starts), total_(config.total_timesteps_with_warm_up()) {}

void ProgressLine::Show(bool force, const TrainingState& state, double epsilon, double last_loss) {
  const auto now = Clock::now();
  if (!force && now - last_shown_ < std::chrono::seconds(1)) return;
  last_shown_ = now;
  // Rate and ETA from the last ~30 s only: the random warm-up is far faster than training, so
  // an average since the start would promise far too early an end.
  samples_.emplace_back(now, state.timestep);
  const bool warming_up = state.timestep < learning_starts_;
  while (samples_.size() > 1 && (now - samples_.front().first > std::chrono::seconds(30) ||
                                 (!warming_up && samples_.front().second < learning_starts_))) {
    samples_.pop_front();  // too old, or from the warm-up once training has begun
  }
  const auto& [oldest_time, oldest_timestep] = samples_.front();
  const double window_s = std::chrono::duration<double>(now - oldest_time).count();
  const double rate = window_s > 0 ? (state.timestep - oldest_timestep) / window_s : 0.0;
  // While warming up, the training rate is not known yet: no ETA rather than a wrong one.
  const double eta = rate > 0 && !warming_up ? (total_ - state.timestep) / rate : std::nan("");
  // The loss is the mean of the last log interval: none yet during the warm-up or just after a resume.
  char loss_text[32] = "-";
  if (!std::isnan(last_loss)) std::snprintf(loss_text, sizeof loss_text, "%.4g", last_loss);
  std::fprintf(stderr, "%s%s [%lld/%lld] %.2f steps/s ETA %s eps %.3f loss %s episodes %lld cubes/ep %.2f   ",
               isatty(2) ? "\r" : "", warming_up ? "random warm-up" : "training",
               static_cast<long long>(state.timestep), static_cast<long long>(total_), rate,
               FormatDuration(eta).c_str(), epsilon, loss_text, static_cast<long long>(state.episodes),
               MeanRecentCubes(state));
  if (!isatty(2)) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace sam::learner
