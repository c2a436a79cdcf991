// The one worker-per-slot loop: each slot's instance is created, stepped and destroyed on the
// slot's own worker thread, and its latest observation is kept in the slot.
#include "learner/vector_env/vector_env.h"

#include <cassert>
#include <exception>
#include <future>
#include <utility>

#include "learner/vector_env/reconnecting_environment.h"
#include "server/concurrency/serial_worker.h"

namespace sam::learner {
namespace {

// Waits for every task (they refer to the caller's frame), then rethrows the first failure.
void WaitForAll(std::vector<std::future<void>>& tasks) {
  std::exception_ptr failure;
  for (auto& task : tasks) {
    try {
      task.get();
    } catch (...) {
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace

struct VectorEnv::Slot {
  concurrency::SerialWorker worker;  // declared first: it outlives the instance
  std::unique_ptr<sim::EnvironmentInterface> instance;
  sim::Observation observation;  // the latest, owned here
};

VectorEnv::VectorEnv(int count, const InstanceFactory& make_instance, std::string description)
    : description_(std::move(description)) {
  assert(count > 0);
  for (int i = 0; i < count; ++i) slots_.push_back(std::make_unique<Slot>());
  std::vector<std::future<void>> created;
  for (int i = 0; i < count; ++i) {
    Slot* slot = slots_[i].get();
    created.push_back(slot->worker.Submit([&make_instance, i, slot] { slot->instance = make_instance(i); }));
  }
  try {
    WaitForAll(created);
  } catch (...) {
    DestroyInstances();  // on their own threads, as the destructor would
    throw;
  }
  spec_ = slots_[0]->instance->spec();
}

VectorEnv::~VectorEnv() { DestroyInstances(); }

void VectorEnv::DestroyInstances() {
  std::vector<std::future<void>> destroyed;
  for (auto& slot : slots_) destroyed.push_back(slot->worker.Submit([s = slot.get()] { s->instance.reset(); }));
  for (auto& f : destroyed) f.wait();
}

std::vector<SlotOutcome> VectorEnv::Run(const std::vector<SlotCommand>& commands) {
  std::vector<SlotOutcome> outcomes(commands.size());
  std::vector<std::future<void>> done;
  done.reserve(commands.size());
  for (std::size_t k = 0; k < commands.size(); ++k) {
    const SlotCommand& command = commands[k];
    assert(command.slot >= 0 && command.slot < size());
    Slot* slot = slots_[command.slot].get();
    done.push_back(
        slot->worker.Submit([this, &command, slot, &outcome = outcomes[k]] { RunOne(command, *slot, outcome); }));
  }
  WaitForAll(done);  // an exception other than InstanceLostError is a bug: it propagates
  return outcomes;
}

void VectorEnv::RunOne(const SlotCommand& command, Slot& slot, SlotOutcome& outcome) {
  outcome.slot = command.slot;
  outcome.kind = command.kind;
  try {
    if (command.kind == SlotCommand::Kind::kReset) {
      slot.observation = slot.instance->Reset(command.seed);  // one copy, into the slot's buffer
    } else {
      // Valid until the instance's next call: copied once, into the slot's buffer.
      const sim::StepResult& result = slot.instance->Step(command.action);
      slot.observation = result.observation;
      outcome.info = result.info;
    }
    outcome.ok = true;
  } catch (const InstanceLostError& error) {
    outcome.error = error.what();
  }
}

const sim::Observation& VectorEnv::observation(int slot) const { return slots_.at(slot)->observation; }

std::optional<sim::SceneSnapshot> VectorEnv::Scene(int slot) {
  Slot* s = slots_.at(slot).get();
  return s->worker.Submit([s] { return s->instance->Scene(); }).get();
}

}  // namespace sam::learner
