// sam_train_step_probe: our double-DQN training step on seeded minibatches, written out for another
// implementation to repeat (scripts/fidelity/compare_trainer.py runs the authors' train() on them).
//
//   sam_train_step_probe --network small --init-seed 0 --batch-seed 0 --steps 10 --out DIR
//
// DIR/manifest.json: the settings, the batches' spec, every parameter's name and shape (names as in the
// authors' state dicts) and each step's loss, gradient norm (before clipping), TD error and Q range.
// DIR/batch_<k>/: the k-th minibatch as .npy files (states and next_states float32 N x C x H x W, next
// states zero where terminal; actions int64; rewards, ministeps, nonterminal float32).
// DIR/parameters_<s>/<name>.npy: every online-network parameter (float32) after s steps (s = 0: initial).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "learner/q_networks/dqn_agent.h"
#include "learner/tools/seeded_train_batches.h"
#include "server/cli/exit_codes.h"

namespace {

using sam::learner::DqnAgent;
using sam::learner::NamedParameter;
using sam::learner::TransitionBatch;
namespace fs = std::filesystem;

std::string NpyShape(const std::vector<std::int64_t>& shape) {
  std::string text = "(";
  for (std::size_t d = 0; d < shape.size(); ++d) text += std::to_string(shape[d]) + (shape.size() == 1 ? "," : ", ");
  if (shape.size() > 1) text.resize(text.size() - 2);
  return text + ")";
}

// NumPy's .npy format, version 1.0: magic, header length, a Python dict literal padded to 64 bytes, data.
void WriteNpy(const fs::path& path, const char* descr, const std::vector<std::int64_t>& shape, const void* data,
              std::size_t bytes) {
  std::string header =
      std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': " + NpyShape(shape) + ", }";
  const std::size_t preamble = 10;
  header.append(63 - (preamble + header.size()) % 64, ' ');
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  const std::uint16_t header_size = static_cast<std::uint16_t>(header.size());
  out.write("\x93NUMPY\x01\x00", 8);
  out.put(static_cast<char>(header_size & 0xff));
  out.put(static_cast<char>(header_size >> 8));
  out << header;
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "': " + std::strerror(errno));
}

void WriteFloats(const fs::path& path, const std::vector<std::int64_t>& shape, const std::vector<float>& values) {
  WriteNpy(path, "<f4", shape, values.data(), values.size() * sizeof(float));
}

fs::path MakeDirectory(const fs::path& path) {
  std::error_code error;
  fs::create_directories(path, error);
  if (error) throw std::runtime_error("cannot create '" + path.string() + "': " + error.message());
  return path;
}

void WriteBatch(const fs::path& directory, const TransitionBatch& batch) {
  const std::vector<std::int64_t> states{batch.size, batch.shape.channels, batch.shape.height, batch.shape.width};
  const std::vector<std::int64_t> per_transition{batch.size};
  WriteFloats(directory / "states.npy", states, batch.states);
  WriteFloats(directory / "next_states.npy", states, batch.next_states);
  WriteNpy(directory / "actions.npy", "<i8", per_transition, batch.actions.data(),
           batch.actions.size() * sizeof(std::int64_t));
  WriteFloats(directory / "rewards.npy", per_transition, batch.rewards);
  WriteFloats(directory / "ministeps.npy", per_transition, batch.ministeps);
  WriteFloats(directory / "nonterminal.npy", per_transition, batch.nonterminal);
}

void WriteParameters(const fs::path& directory, const std::vector<NamedParameter>& parameters) {
  for (const NamedParameter& parameter : parameters) {
    WriteFloats(directory / (parameter.name + ".npy"), parameter.shape, parameter.values);
  }
}

}  // namespace

// A function-try-block: an unknown --network or --device (std::invalid_argument) exits 2.
int main(int argc, char** argv) try {
  using namespace sam::learner;
  CLI::App app{"Our training step on seeded minibatches, written out for comparison"};
  std::string network = "small";
  std::string device = "cpu";
  std::string out;
  int steps = 10;
  SeededBatchSpec spec;
  DqnSettings settings;
  app.add_option("--network", network, "small or paper");
  app.add_option("--init-seed", settings.init_seed, "network initialisation seed");
  app.add_option("--batch-seed", spec.seed, "seed of the minibatches");
  app.add_option("--steps", steps, "training steps (one minibatch each)")->check(CLI::Range(1, 1000));
  app.add_option("--batch-size", spec.batch_size, "transitions per minibatch")->check(CLI::Range(2, 4096));
  app.add_option("--grad-norm-clipping", settings.grad_norm_clipping,
                 "gradient-norm threshold (default 10, the paper's; at 10 the Huber loss's gradients rarely reach it)")
      ->check(CLI::PositiveNumber);
  app.add_option("--device", device, "auto, cpu or cuda");
  app.add_option("--out", out, "directory to write into (made if missing)")->required();
  if (const auto exit_code = sam::cli::ParseFlags(app, argc, argv)) return *exit_code;

  settings.network = MakeNetworkShape(network, NetworkHead::kDenseActionMap, spec.shape.channels, 1);
  settings.height = spec.shape.height;
  settings.width = spec.shape.width;
  settings.device = device;
  spec.batch_count = steps;
  DqnAgent agent(settings);
  spec.num_actions = agent.num_actions();
  const std::vector<TransitionBatch> batches = SeededTrainBatches(spec);

  const fs::path out_dir = MakeDirectory(out);
  nlohmann::json manifest;
  manifest["network"] = network;
  manifest["device"] = agent.device_name();
  manifest["init_seed"] = settings.init_seed;
  manifest["batch_seed"] = spec.seed;
  manifest["steps"] = steps;
  manifest["batch_size"] = spec.batch_size;
  manifest["input_shape"] = {spec.shape.channels, spec.shape.height, spec.shape.width};
  manifest["learning_rate"] = settings.learning_rate;
  manifest["momentum"] = settings.momentum;
  manifest["weight_decay"] = settings.weight_decay;
  manifest["discount_factor"] = settings.discount_factor;
  manifest["grad_norm_clipping"] =
      settings.grad_norm_clipping ? nlohmann::json(*settings.grad_norm_clipping) : nlohmann::json();
  manifest["use_double_dqn"] = settings.use_double_dqn;
  manifest["parameters"] = nlohmann::json::array();
  const std::vector<NamedParameter> initial = agent.OnlineParameters();
  for (const NamedParameter& parameter : initial) {
    manifest["parameters"].push_back({{"name", parameter.name}, {"shape", parameter.shape}});
  }
  WriteParameters(MakeDirectory(out_dir / "parameters_0"), initial);
  manifest["step_stats"] = nlohmann::json::array();
  for (int s = 0; s < steps; ++s) {
    WriteBatch(MakeDirectory(out_dir / ("batch_" + std::to_string(s))), batches[s]);
    const TrainStepStats stats = agent.TrainStep(batches[s]);
    manifest["step_stats"].push_back({{"loss", stats.loss},
                                      {"grad_norm", stats.grad_norm},
                                      {"td_error_mean", stats.td_error_mean},
                                      {"q_min", stats.q_min},
                                      {"q_max", stats.q_max}});
    WriteParameters(MakeDirectory(out_dir / ("parameters_" + std::to_string(s + 1))), agent.OnlineParameters());
    std::fprintf(stderr, "sam_train_step_probe: step %d/%d loss %.6g grad_norm %.6g\n", s + 1, steps, stats.loss,
                 stats.grad_norm);
  }
  std::ofstream manifest_file(out_dir / "manifest.json");
  manifest_file << manifest.dump(2) << '\n';
  manifest_file.close();
  if (!manifest_file) {
    throw std::runtime_error("cannot write '" + (out_dir / "manifest.json").string() + "': " + std::strerror(errno));
  }
  return sam::cli::kExitSuccess;
} catch (const std::exception& error) {
  std::fprintf(stderr, "sam_train_step_probe: %s\n", error.what());
  return sam::cli::ExitCodeFor(error);
}
