// sam_eval: evaluates a TorchScript policy as the paper does (docs/LEARNER.md, "Evaluate"). Flags only.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "learner/config/config_loading.h"
#include "learner/q_networks/device.h"
#include "learner/q_networks/torchscript_policy.h"
#include "learner/training/evaluation.h"
#include "learner/vector_env/server_flags.h"
#include "learner/vector_env/vector_env.h"
#include "server/cli/exit_codes.h"
#include "server/cli/number_checks.h"
#include "server/files/atomic_file.h"

int main(int argc, char** argv) {
  using namespace sam::learner;
  namespace fs = std::filesystem;
  // Logs on stderr; stdout carries only eval.json's text, so `sam_eval ... > eval.json` works.
  spdlog::set_default_logger(spdlog::stderr_color_mt("sam_eval"));
  CLI::App app{"Evaluate a spatial-action-maps policy: cubes per episode and cubes versus distance"};
  std::string model, out_dir, device = "auto";
  ServerFlags server_flags;
  ConfigSources sources;
  EvaluationOptions options;
  int num_envs = 1;
  bool random_policy = false, video = false;
  app.add_option("--model", model, "policy.pt (TorchScript) written by sam_learner");
  app.add_option("--config", sources.config_path, "experiment YAML (default: config.yml beside the model)");
  app.add_option("--env", sources.env_name, "preset environment when there is no config");
  app.add_option("--set", sources.overrides, "key=value override (repeatable)");
  app.add_option("--episodes", options.episodes, "episodes")->check(CLI::PositiveNumber);
  app.add_option("--seed", options.seed, "seed of the first episode's layout; the rest follow");
  app.add_option("--epsilon", options.epsilon, "exploration during evaluation")->check(sam::cli::FiniteRange(0.0, 1.0));
  app.add_option("--envs", num_envs, "in-process instances in parallel")->check(CLI::PositiveNumber);
  server_flags.AddTo(app);
  app.add_option("--out", out_dir, "where eval.json, the curve CSV/PNG and the video go (default <model dir>/eval)");
  app.add_option("--device", device, "auto, cpu or cuda")->check(CLI::IsMember({"auto", "cpu", "cuda"}));
  int threads = 0;
  app.add_option("--threads", threads, "CPU threads for the network (default: one per core)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--random", random_policy, "uniformly random actions instead of a model");
  app.add_flag("--video", video, "record the first episode (with --servers, from each step's GetScene)");
  int pictures = 0;
  app.add_option("--pictures", pictures, "write state + Q-map pictures of the first episode's first N greedy steps");
  if (const auto exit_code = sam::cli::ParseFlags(app, argc, argv)) return *exit_code;
  try {
    SetComputeThreads(threads);
    KeepFreedTensorMemory();
    if (model.empty() && !random_policy) throw std::invalid_argument("give --model policy.pt or --random");
    if (sources.config_path.empty() && !model.empty()) {
      const fs::path beside = fs::path(model).parent_path() / "config.yml";
      if (fs::exists(beside)) sources.config_path = beside.string();
    }
    const LearnerConfig config = LoadConfig(sources);
    if (out_dir.empty()) out_dir = model.empty() ? "eval-random" : (fs::path(model).parent_path() / "eval").string();
    fs::create_directories(out_dir);
    std::unique_ptr<VectorEnv> env;
    const std::vector<std::string> servers = server_flags.ServerList();
    if (servers.empty()) {
      env = MakeInProcessVectorEnv(config.env, num_envs);
    } else {
      ServerConnection connection = server_flags.Connection();
      connection.retry_seed = options.seed;
      env = MakeRemoteVectorEnv(config.env, servers, server_flags.envs_per_server, connection);
    }
    std::unique_ptr<TorchScriptPolicy> policy;
    if (!random_policy) {
      const auto& spec = env->spec();
      policy = std::make_unique<TorchScriptPolicy>(model, spec.channels, spec.height, spec.width, device);
    }
    options.collision_penalty = config.env.collision_penalty;
    options.nonmovement_penalty = config.env.nonmovement_penalty;
    if (video) options.video_path_stem = (fs::path(out_dir) / "episode_0").string();
    if (pictures > 0) {
      options.pictures_dir = (fs::path(out_dir) / "q_maps").string();
      options.max_pictures = pictures;
    }
    EvaluationResult result = Evaluate(policy.get(), *env, options);
    if (policy) result.weights = MeasureWeightHealth(policy->Parameters());
    const std::string json = EvaluationJson(result);
    sam::files::WriteFileAtomically((fs::path(out_dir) / "eval.json").string(), json + "\n");
    WriteCurveCsv(result, (fs::path(out_dir) / "cubes_vs_distance.csv").string());
    WriteCurvePng(result, (fs::path(out_dir) / "cubes_vs_distance.png").string());
    std::cout << json << std::endl;
    const BehaviourCounts& b = result.behaviour;
    const double steps = std::max<std::int64_t>(1, b.steps);
    if (result.weights) {
      std::fprintf(stderr,
                   "sam_eval: %.0f%% of the policy's %lld convolution weights are below %g (a fresh network: ~1%%)\n",
                   100 * result.weights->share_near_zero, static_cast<long long>(result.weights->convolution_weights),
                   result.weights->threshold);
    }
    std::fprintf(stderr,
                 "sam_eval: %zu episodes, %.2f +- %.2f cubes per episode, %.2f m per episode; of %lld steps: "
                 "%.0f%% collisions, %.0f%% non-movements, %.0f%% repeated actions, %.0f%% pushes away; %s\n",
                 result.episodes.size(), result.mean_cubes, result.std_cubes, result.mean_distance_m,
                 static_cast<long long>(b.steps), 100 * b.collisions / steps, 100 * b.nonmovements / steps,
                 100 * b.repeated_actions / steps, 100 * b.pushes_away / steps,
                 (fs::path(out_dir) / "eval.json").string().c_str());
    return sam::cli::kExitSuccess;
  } catch (const std::exception& error) {  // a bad flag or config value (LearnerConfigError, sim::ConfigError) exits 2
    spdlog::error("{}", error.what());
    return sam::cli::ExitCodeFor(error);
  }
}
