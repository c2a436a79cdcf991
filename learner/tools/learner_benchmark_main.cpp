// sam_learner_benchmark: seconds per double-DQN training step (batch 32) and per forward pass
// for each network size and memory format.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <random>

#include "learner/q_networks/device.h"
#include "learner/q_networks/dqn_agent.h"
#include "learner/replay/replay_buffer.h"
#include "server/cli/exit_codes.h"

// A function-try-block: an unknown --network size or --device (std::invalid_argument) exits 2.
int main(int argc, char** argv) try {
  using namespace sam::learner;
  CLI::App app{"Time the learner's training step"};
  std::vector<std::string> sizes{"small", "unet", "paper"};
  std::string device = "auto";
  int steps = 3, batch_size = 32;
  app.add_option("--network", sizes, "network sizes to time");
  std::vector<std::string> formats{"contiguous", "channels_last"};
  app.add_option("--memory-format", formats, "memory formats to time")
      ->check(CLI::IsMember({"contiguous", "channels_last"}));
  app.add_option("--device", device, "auto, cpu or cuda");
  app.add_option("--steps", steps, "timed training steps per size");
  app.add_option("--batch-size", batch_size, "minibatch size");
  int threads = 0;
  app.add_option("--threads", threads, "CPU threads for the network (default: one per core)")
      ->check(CLI::NonNegativeNumber);
  if (const auto exit_code = sam::cli::ParseFlags(app, argc, argv)) return *exit_code;
  SetComputeThreads(threads);
  KeepFreedTensorMemory();
  for (const std::string& size : sizes) {
    for (const std::string& format : formats) {
      DqnSettings settings;
      settings.network = MakeNetworkShape(size, NetworkHead::kDenseActionMap, 4, 1);
      settings.memory_format = format == "channels_last" ? MemoryFormat::kChannelsLast : MemoryFormat::kContiguous;
      settings.device = device;
      DqnAgent agent(settings);
      TransitionBatch batch;
      batch.size = batch_size;
      batch.shape = {4, 96, 96};
      std::mt19937_64 rng(0);
      std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
      batch.states.resize(batch_size * batch.shape.floats());
      for (float& v : batch.states) v = uniform(rng);
      batch.next_states = batch.states;
      batch.actions.assign(batch_size, 4000);
      batch.rewards.assign(batch_size, 1.0f);
      batch.ministeps.assign(batch_size, 1.0f);
      batch.nonterminal.assign(batch_size, 1.0f);
      agent.TrainStep(batch);  // warm-up
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < steps; ++i) agent.TrainStep(batch);
      const auto t1 = std::chrono::steady_clock::now();
      for (int i = 0; i < steps; ++i) agent.QValues(batch.states.data(), 1);
      const auto t2 = std::chrono::steady_clock::now();
      std::printf(
          "{\"network\": \"%s\", \"memory_format\": \"%s\", \"device\": \"%s\", \"parameters\": %lld, "
          "\"train_step_s\": %.4f, \"forward_1_s\": %.5f, \"train_steps_per_s\": %.2f}\n",
          size.c_str(), format.c_str(), agent.device_name().c_str(), static_cast<long long>(agent.parameter_count()),
          std::chrono::duration<double>(t1 - t0).count() / steps,
          std::chrono::duration<double>(t2 - t1).count() / steps,
          steps / std::chrono::duration<double>(t1 - t0).count());
      std::fflush(stdout);
    }
  }
  return sam::cli::kExitSuccess;
} catch (const std::exception& error) {
  std::fprintf(stderr, "sam_learner_benchmark: %s\n", error.what());
  return sam::cli::ExitCodeFor(error);
}
