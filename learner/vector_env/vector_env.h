// A fixed set of environment instances ("slots") stepped in parallel, each slot on its own
// worker thread and each instance behind sim::EnvironmentInterface: in-process
// sim::Environments, or instances on remote sam_env_servers (reconnected when lost). The learner
// and the evaluator drive either through this one class; only the factory differs.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "learner/vector_env/server_connection.h"
#include "server/sim/config.h"
#include "server/sim/environment.h"
#include "server/sim/environment_interface.h"

namespace sam::learner {

struct SlotCommand {
  enum class Kind { kReset, kStep };
  int slot = 0;
  Kind kind = Kind::kStep;
  int action = 0;          // kStep
  std::uint64_t seed = 0;  // kReset: the episode's seed
};

// The observation is not here: it stays in its slot (VectorEnv::observation).
struct SlotOutcome {
  int slot = 0;
  SlotCommand::Kind kind = SlotCommand::Kind::kStep;
  bool ok = false;     // false: the instance was lost (server died); the slot must be reset again
  sim::StepInfo info;  // kStep only
  std::string error;   // why not ok
};

// Thrown by a slot's instance that is lost (its server died, or it waits to reconnect): the slot
// reports ok = false and the run goes on. Any other exception from an instance is a bug and
// propagates out of VectorEnv::Run.
class InstanceLostError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class VectorEnv {
 public:
  // Makes slot `slot`'s instance. Called on that slot's worker thread, which runs every Reset
  // and Step of it and destroys it (the constructor reads its spec once, after it is made).
  using InstanceFactory = std::function<std::unique_ptr<sim::EnvironmentInterface>(int slot)>;

  // Creates `count` instances in parallel. If any creation throws, the instances already made
  // are destroyed and the lowest failing slot's exception is rethrown.
  VectorEnv(int count, const InstanceFactory& make_instance, std::string description);
  ~VectorEnv();
  VectorEnv(const VectorEnv&) = delete;
  VectorEnv& operator=(const VectorEnv&) = delete;

  int size() const { return static_cast<int>(slots_.size()); }
  const sim::EnvSpec& spec() const { return spec_; }  // slot 0's; every slot runs the same config
  // Runs every command (at most one per slot) in parallel; outcomes come back in command order.
  // A lost instance gives ok = false; the next kReset on that slot reconnects (with backoff)
  // and recreates it.
  std::vector<SlotOutcome> Run(const std::vector<SlotCommand>& commands);
  // The slot's latest observation, held in the slot until its next command (no copy out).
  // After an outcome with ok = false it is stale: the slot must be reset.
  const sim::Observation& observation(int slot) const;
  // The true scene of a slot, for pictures and videos: an in-process simulation's own, a remote
  // instance's through GetScene; nullopt for other instances or when GetScene fails.
  std::optional<sim::SceneSnapshot> Scene(int slot);
  const std::string& Describe() const { return description_; }  // "4 in-process instance(s)", ...

 private:
  struct Slot;
  void RunOne(const SlotCommand& command, Slot& slot, SlotOutcome& outcome);
  void DestroyInstances();

  std::vector<std::unique_ptr<Slot>> slots_;
  sim::EnvSpec spec_;
  std::string description_;
};

// `count` in-process instances of `config`.
std::unique_ptr<VectorEnv> MakeInProcessVectorEnv(const sim::EnvConfig& config, int count);

// `envs_per_server` instances on each server. A host name that resolves to several addresses
// counts as one server per address. Throws std::runtime_error when an instance cannot be
// created, std::invalid_argument when a server refuses the config, an address is malformed or
// the TLS root certificate cannot be read (naming the file).
std::unique_ptr<VectorEnv> MakeRemoteVectorEnv(const sim::EnvConfig& config, const std::vector<std::string>& servers,
                                               int envs_per_server, const ServerConnection& connection = {});

}  // namespace sam::learner
