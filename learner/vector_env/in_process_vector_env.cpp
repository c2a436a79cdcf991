// In-process instances: one sim::Environment per slot, created and stepped on its own thread.
#include <cassert>

#include "server/concurrency/serial_worker.h"
#include "learner/vector_env/vector_env.h"

namespace sam::learner {
namespace {

class InProcessVectorEnv : public VectorEnv {
 public:
  InProcessVectorEnv(const sim::EnvConfig& config, int count) {
    assert(count > 0);
    workers_.resize(count);
    environments_.resize(count);
    std::vector<std::future<void>> created;
    for (int i = 0; i < count; ++i) {
      workers_[i] = std::make_unique<concurrency::SerialWorker>();
      created.push_back(workers_[i]->Submit([this, i, config] {
        environments_[i] = std::make_unique<sim::Environment>(config);
      }));
    }
    for (auto& f : created) f.get();  // rethrows ConfigError
    spec_ = environments_[0]->spec();
  }

  ~InProcessVectorEnv() override {
    std::vector<std::future<void>> destroyed;
    for (std::size_t i = 0; i < workers_.size(); ++i) {
      destroyed.push_back(workers_[i]->Submit([this, i] { environments_[i].reset(); }));
    }
    for (auto& f : destroyed) f.wait();
  }

  int size() const override { return static_cast<int>(environments_.size()); }
  const sim::EnvSpec& spec() const override { return spec_; }

  std::vector<SlotOutcome> Run(const std::vector<SlotCommand>& commands) override {
    std::vector<SlotOutcome> outcomes(commands.size());
    std::vector<std::future<void>> done;
    for (std::size_t k = 0; k < commands.size(); ++k) {
      const SlotCommand command = commands[k];
      assert(command.slot >= 0 && command.slot < size());
      done.push_back(workers_[command.slot]->Submit([this, command, &outcome = outcomes[k]] {
        outcome.slot = command.slot;
        outcome.kind = command.kind;
        sim::Environment& env = *environments_[command.slot];
        if (command.kind == SlotCommand::Kind::kReset) {
          outcome.observation = env.Reset(command.seed);
        } else {
          sim::StepResult result = env.Step(command.action);
          outcome.observation = std::move(result.observation);
          outcome.info = result.info;
        }
        outcome.ok = true;
      }));
    }
    for (auto& f : done) f.get();  // an in-process failure is a bug: let it propagate
    return outcomes;
  }

  std::optional<sim::SceneSnapshot> Scene(int slot) override {
    std::optional<sim::SceneSnapshot> scene;
    workers_.at(slot)->Submit([&] { scene = environments_[slot]->Scene(); }).get();
    return scene;
  }

  std::string Describe() const override { return std::to_string(size()) + " in-process instance(s)"; }

 private:
  std::vector<std::unique_ptr<concurrency::SerialWorker>> workers_;
  std::vector<std::unique_ptr<sim::Environment>> environments_;
  sim::EnvSpec spec_;
};

}  // namespace

std::unique_ptr<VectorEnv> MakeInProcessVectorEnv(const sim::EnvConfig& config, int count) {
  return std::make_unique<InProcessVectorEnv>(config, count);
}

}  // namespace sam::learner
