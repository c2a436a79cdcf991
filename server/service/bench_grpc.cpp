// sam_bench_grpc: the same random-action workload in-process and through a real sam_env_server
// process on loopback. Reports median step latency (unary Step, StepStream, in-process, and the
// per-step paired overhead) and aggregate steps/s with 1, 2 and 4 instances stepped in parallel.
//   sam_bench_grpc --env SmallEmpty --steps 300 --seconds 5
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <random>
#include <thread>

#include "server/client/env_client.h"
#include "server/service/server_process.h"
#include "server/sim/config.h"
#include "server/sim/environment.h"

namespace {

using Clock = std::chrono::steady_clock;

double Milliseconds(Clock::duration duration) { return std::chrono::duration<double, std::milli>(duration).count(); }

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

// One fixed action sequence (seeded), replayed identically by every runner; an episode that
// ends is reset with the next seed.
std::vector<int> RandomActions(int count, int num_actions, std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  std::uniform_int_distribution<int> pick(0, num_actions - 1);
  std::vector<int> actions(static_cast<std::size_t>(count));
  for (int& action : actions) action = pick(generator);
  return actions;
}

template <typename ResetFn, typename StepFn>
std::vector<double> TimeSteps(const std::vector<int>& actions, std::uint64_t seed, ResetFn reset, StepFn step) {
  std::vector<double> latencies_ms;
  reset(seed);
  for (int action : actions) {
    const auto start = Clock::now();
    const bool done = step(action);
    latencies_ms.push_back(Milliseconds(Clock::now() - start));
    if (done) reset(++seed);
  }
  return latencies_ms;
}

}  // namespace

int main(int argc, char** argv) {
  std::string env_name = "SmallEmpty";
  std::string server_binary = sam::service::ExecutableDirectory() + "/sam_env_server";
  int steps = 300;
  double seconds_per_run = 5.0;
  std::uint64_t seed = 0;
  CLI::App app{"sam_bench_grpc: step latency and throughput through sam_env_server vs in-process"};
  app.add_option("--env", env_name, "preset")->capture_default_str();
  app.add_option("--server-binary", server_binary, "sam_env_server to start")->capture_default_str();
  app.add_option("--steps", steps, "steps per latency run")->capture_default_str();
  app.add_option("--seconds", seconds_per_run, "seconds per throughput run")->capture_default_str();
  app.add_option("--seed", seed, "first episode seed; actions are drawn from it too")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);

  const sam::sim::EnvConfig config = sam::sim::PresetConfig(env_name);
  sam::service::ServerProcess server(server_binary,
                                     {"--env", env_name, "--threads", "4", "--max-envs", "16",
                                      "--stats-interval", "0", "--log-level", "warn"});
  sam::client::EnvClientOptions client_options;
  client_options.address = server.address();
  auto client = std::make_shared<sam::client::EnvClient>(client_options);
  client->Connect();

  // --- Latency: in-process, unary gRPC, stream gRPC; same seeds and actions. -----------------
  sam::sim::Environment local(config);
  const std::vector<int> actions = RandomActions(steps, local.spec().num_actions, seed);
  // Warm up both sides (first renders, allocations).
  local.Reset(seed);
  local.Step(actions[0]);
  const std::vector<double> local_ms = TimeSteps(
      actions, seed, [&](std::uint64_t s) { local.Reset(s); },
      [&](int action) { return local.Step(action).info.done; });

  sam::client::RemoteEnvironment remote(client, {env_name, {}, std::nullopt});
  remote.Reset(seed);
  remote.Step(actions[0]);
  const std::vector<double> unary_ms = TimeSteps(
      actions, seed, [&](std::uint64_t s) { remote.Reset(s); },
      [&](int action) { return remote.Step(action).info.done; });

  std::unique_ptr<sam::client::EnvClient::StepStream> stream;
  const std::vector<double> stream_ms = TimeSteps(
      actions, seed,
      [&](std::uint64_t s) {
        stream.reset();  // a stream cannot carry Reset; reopen after each one
        remote.Reset(s);
        stream = client->OpenStepStream(remote.env_id());
      },
      [&](int action) { return stream->Step(action).info.done; });
  stream.reset();

  std::vector<double> unary_overhead_ms, stream_overhead_ms;
  for (std::size_t i = 0; i < local_ms.size(); ++i) {
    unary_overhead_ms.push_back(unary_ms[i] - local_ms[i]);
    stream_overhead_ms.push_back(stream_ms[i] - local_ms[i]);
  }
  std::printf("env %s, %d steps of seeded random actions (seed %llu)\n", env_name.c_str(), steps,
              static_cast<unsigned long long>(seed));
  std::printf("median step latency: in-process %.3f ms, gRPC unary %.3f ms, gRPC stream %.3f ms\n",
              Median(local_ms), Median(unary_ms), Median(stream_ms));
  std::printf("median paired overhead per step: unary %.3f ms, stream %.3f ms\n", Median(unary_overhead_ms),
              Median(stream_overhead_ms));
  remote.Close();

  // --- Throughput: K instances stepped by K client threads at once. --------------------------
  std::printf("aggregate throughput (%.0f s per run, server --threads 4):\n", seconds_per_run);
  for (int instances : {1, 2, 4}) {
    std::atomic<long> total_steps{0};
    std::vector<std::thread> threads;
    const auto start = Clock::now();
    const auto stop_at = start + std::chrono::duration<double>(seconds_per_run);
    for (int k = 0; k < instances; ++k) {
      threads.emplace_back([&, k] {
        sam::client::RemoteEnvironment env(client, {env_name, {}, std::nullopt});
        std::uint64_t episode_seed = seed + 1000 * static_cast<std::uint64_t>(k);
        const std::vector<int> sequence = RandomActions(100000, env.spec().num_actions, episode_seed);
        env.Reset(episode_seed);
        auto next = sequence.begin();
        while (Clock::now() < stop_at) {
          if (env.Step(*next++).info.done) env.Reset(++episode_seed);
          total_steps.fetch_add(1);
        }
      });
    }
    for (auto& thread : threads) thread.join();
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    std::printf("  %d instance%s: %.1f steps/s\n", instances, instances == 1 ? " " : "s",
                static_cast<double>(total_steps.load()) / elapsed_s);
  }
  const int exit_status = server.Stop();
  std::printf("server exit status after SIGTERM: %d\n", exit_status);
  return 0;
}
