// Per-environment step and reset timings with the paper config and random actions from a fixed
// seed; prints one JSON line per environment (medians of the per-step breakdown).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "server/cli/exit_codes.h"
#include "server/sim/environment.h"

namespace {

double Percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1) + 0.5);
  return values[std::min(index, values.size() - 1)];
}

}  // namespace

// A function-try-block: an unknown --env (std::invalid_argument) exits 2, an EGL failure 1.
int main(int argc, char** argv) try {
  CLI::App app{"sam_bench_env: median step and reset times of each environment (paper config, random actions)"};
  std::vector<std::string> envs = sam::sim::PresetNames();
  int steps = 300;
  std::uint64_t seed = 0;
  app.add_option("--env", envs, "environments to measure (default: all four)");
  app.add_option("--steps", steps, "steps per environment")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed of the layouts and of the random actions");
  if (const auto exit_code = sam::cli::ParseFlags(app, argc, argv)) return *exit_code;

  for (const std::string& name : envs) {
    sam::sim::Environment env(sam::sim::PresetConfig(name));
    std::mt19937_64 action_random(seed);
    std::uniform_int_distribution<int> random_action(0, env.spec().num_actions - 1);
    std::vector<double> step_ms, reset_ms, physics_ms, render_ms, mapping_ms, paths_ms, physics_steps, renders,
        physics_step_us;
    env.Reset(seed);
    reset_ms.push_back(env.last_timings().total_ms);
    for (int s = 0; s < steps; ++s) {
      const sam::sim::StepResult& result = env.Step(random_action(action_random));
      const sam::sim::StepTimings& t = env.last_timings();
      step_ms.push_back(t.total_ms);
      physics_ms.push_back(t.physics_ms);
      render_ms.push_back(t.render_ms);
      mapping_ms.push_back(t.mapping_ms);
      paths_ms.push_back(t.paths_ms);
      physics_steps.push_back(result.info.physics_steps);
      renders.push_back(t.renders);
      if (result.info.physics_steps > 0) physics_step_us.push_back(1000.0 * t.physics_ms / result.info.physics_steps);
      if (result.info.done) {
        env.Reset();
        reset_ms.push_back(env.last_timings().total_ms);
      }
    }
    nlohmann::json line = {
        {"env", name},
        {"steps", steps},
        {"median_step_ms", Percentile(step_ms, 0.5)},
        {"p90_step_ms", Percentile(step_ms, 0.9)},
        {"median_reset_ms", Percentile(reset_ms, 0.5)},
        {"physics_ms", Percentile(physics_ms, 0.5)},
        {"render_ms", Percentile(render_ms, 0.5)},
        {"mapping_ms", Percentile(mapping_ms, 0.5)},
        {"paths_ms", Percentile(paths_ms, 0.5)},
        {"median_physics_steps", Percentile(physics_steps, 0.5)},
        {"median_renders", Percentile(renders, 0.5)},
        {"median_physics_step_us", Percentile(physics_step_us, 0.5)},
        {"resets", reset_ms.size()},
    };
    std::cout << line.dump() << std::endl;
  }
  return sam::cli::kExitSuccess;
} catch (const std::exception& error) {
  std::cerr << "sam_bench_env: " << error.what() << "\n";
  return sam::cli::ExitCodeFor(error);
}
