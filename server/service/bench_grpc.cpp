// sam_bench_grpc: the same random-action workload in-process and through a real sam_env_server
// process on loopback. Reports median step latency (unary Step, StepStream, in-process, and the
// per-step paired overhead) and aggregate steps/s with 1, 2 and 4 instances stepped in parallel.
//   sam_bench_grpc --env SmallEmpty --steps 300 --seconds 5
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "sam/v1/environment.grpc.pb.h"
#include "server/cli/exit_codes.h"
#include "server/cli/number_checks.h"
#include "server/client/env_client.h"
#include "server/harness/server_process.h"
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

}  // namespace

// A function-try-block: an unknown --env (std::invalid_argument) exits 2, a server that fails 1.
int main(int argc, char** argv) try {
  spdlog::set_default_logger(spdlog::stderr_color_mt("sam_bench_grpc"));  // logs on stderr, results on stdout
  std::string env_name = "SmallEmpty";
  std::string server_binary = sam::service::ExecutableDirectory() + "/sam_env_server";
  int steps = 300;
  double seconds_per_run = 5.0;
  std::uint64_t seed = 0;
  int server_threads = 4;
  CLI::App app{"sam_bench_grpc: step latency and throughput through sam_env_server vs in-process"};
  app.add_option("--env", env_name, "preset")->capture_default_str();
  app.add_option("--server-binary", server_binary, "sam_env_server to start")->capture_default_str();
  app.add_option("--steps", steps, "steps per latency run")->capture_default_str()->check(CLI::Range(1, 1000000));
  app.add_option("--seconds", seconds_per_run, "seconds per throughput run")
      ->capture_default_str()
      ->check(sam::cli::FiniteRange(0.1, 3600.0));
  app.add_option("--server-threads", server_threads, "the server's --threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  app.add_option("--seed", seed, "first episode seed; actions are drawn from it too")->capture_default_str();
  if (const auto exit_code = sam::cli::ParseFlags(app, argc, argv)) return *exit_code;
  spdlog::set_level(spdlog::level::warn);

  const sam::sim::EnvConfig config = sam::sim::PresetConfig(env_name);
  sam::service::ServerProcess server(server_binary,
                                     {"--env", env_name, "--threads", std::to_string(server_threads), "--max-envs",
                                      "16", "--stats-interval", "0", "--log-level", "warn"});
  sam::client::EnvClientOptions client_options;
  client_options.address = server.address();
  auto client = std::make_shared<sam::client::EnvClient>(client_options);
  client->Connect();

  // --- Latency: in-process, unary gRPC, stream gRPC; same seeds and actions. -----------------
  // The three run interleaved, step by step, so a load change on the machine hits all three
  // alike; with the same seeds and actions their trajectories are identical.
  sam::sim::Environment local(config);
  const std::vector<int> actions = RandomActions(steps, local.spec().num_actions, seed);
  sam::client::RemoteEnvironment unary(client, {env_name, {}, std::nullopt});
  sam::client::RemoteEnvironment streamed(client, {env_name, {}, std::nullopt});
  std::unique_ptr<sam::client::EnvClient::StepStream> stream;
  // The unary path goes through the raw stub to read server_step_ms (the simulation's own
  // time on the server), which splits the overhead into transport and server-side parts.
  auto stub = sam::v1::Environment::NewStub(grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));
  auto raw_step = [&](int action, double* server_ms) {
    grpc::ClientContext context;
    sam::v1::StepRequest request;
    request.set_env_id(unary.env_id());
    request.set_action(action);
    sam::v1::StepResponse response;
    const grpc::Status status = stub->Step(&context, request, &response);
    if (!status.ok()) throw std::runtime_error("Step failed: " + status.error_message());
    *server_ms = response.server_step_ms();
    return response.done();
  };
  auto reset_all = [&](std::uint64_t episode_seed) {
    stream.reset();  // a stream carries steps only; reopen it after each Reset
    local.Reset(episode_seed);
    unary.Reset(episode_seed);
    streamed.Reset(episode_seed);
    stream = client->OpenStepStream(streamed.env_id());
  };
  // Warm up (first renders, allocations, the stream's first message).
  reset_all(seed);
  local.Step(actions[0]);
  double ignored_ms = 0.0;
  raw_step(actions[0], &ignored_ms);
  stream->Step(actions[0]);
  reset_all(seed);

  std::vector<double> local_ms, unary_ms, stream_ms, unary_overhead_ms, stream_overhead_ms, server_sim_ms;
  std::uint64_t episode_seed = seed;
  for (int action : actions) {
    auto start = Clock::now();
    const bool done = local.Step(action).info.done;
    local_ms.push_back(Milliseconds(Clock::now() - start));
    start = Clock::now();
    double server_ms = 0.0;
    const bool unary_done = raw_step(action, &server_ms);
    unary_ms.push_back(Milliseconds(Clock::now() - start));
    server_sim_ms.push_back(server_ms);
    start = Clock::now();
    const bool stream_done = stream->Step(action).info.done;
    stream_ms.push_back(Milliseconds(Clock::now() - start));
    if (done != unary_done || done != stream_done) {
      std::fprintf(stderr, "trajectories diverged: the server is not deterministic\n");
      return 1;
    }
    unary_overhead_ms.push_back(unary_ms.back() - local_ms.back());
    stream_overhead_ms.push_back(stream_ms.back() - local_ms.back());
    if (done) reset_all(++episode_seed);
  }
  stream.reset();
  std::printf("env %s, %d steps of seeded random actions (seed %llu)\n", env_name.c_str(), steps,
              static_cast<unsigned long long>(seed));
  std::printf("median step latency: in-process %.3f ms, gRPC unary %.3f ms, gRPC stream %.3f ms\n", Median(local_ms),
              Median(unary_ms), Median(stream_ms));
  std::printf("median paired overhead per step: unary %.3f ms, stream %.3f ms\n", Median(unary_overhead_ms),
              Median(stream_overhead_ms));
  std::vector<double> transport_ms;
  for (std::size_t i = 0; i < unary_ms.size(); ++i) transport_ms.push_back(unary_ms[i] - server_sim_ms[i]);
  if (std::getenv("SAM_BENCH_DUMP")) {
    for (std::size_t i = 0; i < unary_ms.size(); ++i)
      std::fprintf(stderr, "dump %zu local %.3f unary %.3f server %.3f stream %.3f\n", i, local_ms[i], unary_ms[i],
                   server_sim_ms[i], stream_ms[i]);
  }
  std::printf("unary split: simulation on the server %.3f ms (in-process %.3f ms), the rest %.3f ms\n",
              Median(server_sim_ms), Median(local_ms), Median(transport_ms));
  std::vector<double> round_trip_ms;
  for (int i = 0; i < 200; ++i) {
    const auto start = Clock::now();
    client->GetServerInfo();
    round_trip_ms.push_back(Milliseconds(Clock::now() - start));
  }
  std::printf("median GetServerInfo round trip (no simulation): %.3f ms\n", Median(round_trip_ms));
  unary.Close();
  streamed.Close();

  // --- Throughput: K instances stepped by K client threads at once. --------------------------
  std::printf("aggregate throughput (%.0f s per run, server --threads %d):\n", seconds_per_run, server_threads);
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
  return sam::cli::kExitSuccess;
} catch (const std::exception& error) {
  std::fprintf(stderr, "sam_bench_grpc: %s\n", error.what());
  return sam::cli::ExitCodeFor(error);
}
