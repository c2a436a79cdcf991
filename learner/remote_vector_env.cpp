// Remote instances on sam_env_servers through sam_env_client. An instance lives on the server
// that created it, so a lost server loses its instances: the slot reports ok = false, and the
// next reset of that slot reconnects with exponential backoff and creates a new instance.

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "server/concurrency/serial_worker.h"
#include "learner/vector_env.h"
#include "server/client/env_client.h"

namespace sam::learner {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds kFirstBackoff{250};
constexpr std::chrono::milliseconds kMaxBackoff{8000};

struct RemoteSlot {
  std::shared_ptr<client::EnvClient> client;
  std::unique_ptr<client::RemoteEnvironment> env;  // null while lost
  Clock::time_point next_attempt = Clock::now();
  std::chrono::milliseconds backoff = kFirstBackoff;
  std::unique_ptr<concurrency::SerialWorker> worker;
};

class RemoteVectorEnv : public VectorEnv {
 public:
  RemoteVectorEnv(const sim::EnvConfig& config, const std::vector<std::string>& addresses, int envs_per_server)
      : addresses_(addresses), envs_per_server_(envs_per_server) {
    request_.overrides = sim::ConfigToKeyValues(config);
    for (const auto& address : addresses) {
      client::EnvClientOptions options;
      options.address = address;
      options.call_timeout = std::chrono::milliseconds(20000);
      options.connect_timeout = std::chrono::milliseconds(10000);
      auto shared = std::make_shared<client::EnvClient>(options);
      for (int k = 0; k < envs_per_server; ++k) {
        auto slot = std::make_unique<RemoteSlot>();
        slot->client = shared;
        slot->worker = std::make_unique<concurrency::SerialWorker>();
        slots_.push_back(std::move(slot));
      }
    }
    // Create every instance now: a server that cannot be reached at start is a user error.
    std::vector<std::future<void>> created;
    for (auto& slot : slots_) {
      created.push_back(slot->worker->Submit([this, s = slot.get()] {
        s->env = std::make_unique<client::RemoteEnvironment>(s->client, request_);
      }));
    }
    for (std::size_t i = 0; i < created.size(); ++i) {
      try {
        created[i].get();
      } catch (const std::exception& error) {
        throw std::runtime_error("cannot create an environment on server " + addresses_[i / envs_per_server_] +
                                 ": " + error.what());
      }
    }
    spec_ = slots_[0]->env->spec();
  }

  ~RemoteVectorEnv() override {
    std::vector<std::future<void>> closed;
    for (auto& slot : slots_) closed.push_back(slot->worker->Submit([s = slot.get()] { s->env.reset(); }));
    for (auto& f : closed) f.wait();
  }

  int size() const override { return static_cast<int>(slots_.size()); }
  const sim::EnvSpec& spec() const override { return spec_; }

  std::vector<SlotOutcome> Run(const std::vector<SlotCommand>& commands) override {
    std::vector<SlotOutcome> outcomes(commands.size());
    std::vector<std::future<void>> done;
    for (std::size_t k = 0; k < commands.size(); ++k) {
      const SlotCommand command = commands[k];
      RemoteSlot* slot = slots_.at(command.slot).get();
      done.push_back(slot->worker->Submit([this, command, slot, &outcome = outcomes[k]] {
        outcome.slot = command.slot;
        outcome.kind = command.kind;
        RunOne(command, *slot, outcome);
      }));
    }
    for (auto& f : done) f.get();
    return outcomes;
  }

  std::optional<sim::SceneSnapshot> Scene(int) override { return std::nullopt; }

  std::string Describe() const override {
    return std::to_string(addresses_.size()) + " server(s) x " + std::to_string(envs_per_server_) + " instance(s)";
  }

 private:
  void RunOne(const SlotCommand& command, RemoteSlot& slot, SlotOutcome& outcome) {
    const std::string& address = slot.client->options().address;
    try {
      if (command.kind == SlotCommand::Kind::kReset) {
        if (!slot.env) {
          if (Clock::now() < slot.next_attempt) {
            outcome.error = "waiting to reconnect to " + address;
            return;
          }
          slot.env = std::make_unique<client::RemoteEnvironment>(slot.client, request_);
          spdlog::info("slot {}: reconnected to {} (instance {})", command.slot, address, slot.env->env_id());
        }
        outcome.observation = slot.env->Reset(command.seed);
      } else {
        if (!slot.env) {
          outcome.error = "instance lost; reset the slot first";
          return;
        }
        sim::StepResult result = slot.env->Step(command.action);
        outcome.observation = std::move(result.observation);
        outcome.info = result.info;
      }
      outcome.ok = true;
      slot.backoff = kFirstBackoff;
    } catch (const client::EnvClientError& error) {
      if (error.code() == client::RpcCode::kInvalidArgument) throw;  // a bad action is our bug
      outcome.error = error.what();
      spdlog::warn("slot {}: {}; retrying in {} ms", command.slot, error.what(), slot.backoff.count());
      slot.env.reset();
      slot.next_attempt = Clock::now() + slot.backoff;
      slot.backoff = std::min(slot.backoff * 2, kMaxBackoff);
    }
  }

  std::vector<std::string> addresses_;
  int envs_per_server_;
  client::EnvRequest request_;
  std::vector<std::unique_ptr<RemoteSlot>> slots_;
  sim::EnvSpec spec_;
};

}  // namespace

std::unique_ptr<VectorEnv> MakeRemoteVectorEnv(const sim::EnvConfig& config, const std::vector<std::string>& servers,
                                               int envs_per_server) {
  if (servers.empty() || envs_per_server <= 0) {
    throw std::invalid_argument("--servers needs at least one server and --envs-per-server >= 1");
  }
  return std::make_unique<RemoteVectorEnv>(config, ExpandServerAddresses(servers), envs_per_server);
}

}  // namespace sam::learner
