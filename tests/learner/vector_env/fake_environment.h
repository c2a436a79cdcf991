// A fake sim::EnvironmentInterface for the vector env and actor loop tests: a 1x2x2 observation
// that says which slot, seed and step it comes from, a log of the calls it took (and on which
// thread), and a switch that makes it fail as a lost server does.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "learner/vector_env/reconnecting_environment.h"
#include "learner/vector_env/vector_env.h"
#include "server/client/env_client.h"
#include "server/sim/environment_interface.h"

namespace sam::learner::testing {

// What every fake of a test shares: the calls, in order, and the switches.
struct FakeWorld {
  std::mutex mutex;
  std::vector<std::string> calls;                        // "make 0", "reset 1 seed 7", "step 0 action 3", "destroy 0"
  std::vector<std::pair<int, std::thread::id>> threads;  // (slot, thread) of every call
  std::atomic<bool> server_down{false};                  // Reset and Step throw UNAVAILABLE, as a dead server does
  std::atomic<int> fail_step_of_slot{-1};                // that slot's Step throws std::logic_error (a bug)
  std::atomic<int> lose_step_of_slot{-1};                // that slot's Step throws InstanceLostError

  void Record(int slot, std::string call) {
    std::lock_guard<std::mutex> lock(mutex);
    calls.push_back(std::move(call));
    threads.emplace_back(slot, std::this_thread::get_id());
  }
  std::vector<std::string> Calls() {
    std::lock_guard<std::mutex> lock(mutex);
    return calls;
  }
};

inline sim::EnvSpec FakeSpec() {
  sim::EnvSpec spec;
  spec.channels = 1;
  spec.height = 2;
  spec.width = 2;
  spec.channel_names = {"fake"};
  spec.num_actions = 4;
  return spec;
}

class FakeEnvironment : public sim::EnvironmentInterface {
 public:
  FakeEnvironment(FakeWorld& world, int slot) : world_(world), slot_(slot), spec_(FakeSpec()) {
    world_.Record(slot_, "make " + std::to_string(slot_));
    result_.observation = {1, 2, 2, std::vector<float>(4, 0.0f)};
  }
  ~FakeEnvironment() override { world_.Record(slot_, "destroy " + std::to_string(slot_)); }

  const sim::EnvSpec& spec() const override { return spec_; }

  // Observation: {slot, seed, steps, last action}.
  const sim::Observation& Reset(std::optional<std::uint64_t> seed = std::nullopt) override {
    world_.Record(slot_, "reset " + std::to_string(slot_) + " seed " + std::to_string(seed.value_or(0)));
    if (world_.server_down) throw client::EnvClientError(client::RpcCode::kUnavailable, "Reset", "fake:1", "gone");
    seed_ = seed.value_or(0);
    steps_ = 0;
    result_.observation.data = {static_cast<float>(slot_), static_cast<float>(seed_), 0.0f, -1.0f};
    return result_.observation;
  }

  const sim::StepResult& Step(int action) override {
    world_.Record(slot_, "step " + std::to_string(slot_) + " action " + std::to_string(action));
    if (world_.server_down) throw client::EnvClientError(client::RpcCode::kUnavailable, "Step", "fake:1", "gone");
    if (world_.fail_step_of_slot == slot_) throw std::logic_error("a bug in slot " + std::to_string(slot_));
    if (world_.lose_step_of_slot == slot_) throw InstanceLostError("slot " + std::to_string(slot_) + " lost");
    if (action < 0 || action >= spec_.num_actions) {
      throw client::EnvClientError(client::RpcCode::kInvalidArgument, "Step", "fake:1", "bad action");
    }
    ++steps_;
    result_.observation.data = {static_cast<float>(slot_), static_cast<float>(seed_), static_cast<float>(steps_),
                                static_cast<float>(action)};
    result_.info = {};
    result_.info.reward = action;
    result_.info.steps = steps_;
    return result_;
  }

 private:
  FakeWorld& world_;
  int slot_;
  sim::EnvSpec spec_;
  std::uint64_t seed_ = 0;
  int steps_ = 0;
  sim::StepResult result_;
};

inline std::unique_ptr<VectorEnv> MakeFakeVectorEnv(FakeWorld& world, int count) {
  return std::make_unique<VectorEnv>(
      count, [&world](int slot) { return std::make_unique<FakeEnvironment>(world, slot); }, "fakes");
}

}  // namespace sam::learner::testing
