// Remote instances on sam_env_servers through sam_env_client. An instance lives on the server
// that created it, so a lost server loses its instances: the slot reports ok = false, and the
// next reset of that slot reconnects, after a delay that doubles up to about a second (with
// jitter), and creates a new instance. Each attempt uses a fresh channel, so that gRPC's own
// connection backoff (which grows to minutes) never holds back a server that is back.

#include <algorithm>
#include <chrono>
#include <random>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "server/concurrency/serial_worker.h"
#include "learner/vector_env/vector_env.h"
#include "server/client/env_client.h"

namespace sam::learner {
namespace {

using Clock = std::chrono::steady_clock;

struct RemoteSlot {
  std::shared_ptr<client::EnvClient> client;
  std::unique_ptr<client::RemoteEnvironment> env;  // null while lost
  Clock::time_point next_attempt = Clock::now();
  std::chrono::milliseconds delay = kFirstRetryDelay;
  std::mt19937_64 jitter;
  std::unique_ptr<concurrency::SerialWorker> worker;
};

class RemoteVectorEnv : public VectorEnv {
 public:
  RemoteVectorEnv(const sim::EnvConfig& config, const std::vector<std::string>& addresses, int envs_per_server,
                  const ServerConnection& connection)
      : addresses_(addresses), envs_per_server_(envs_per_server), secured_(connection.use_tls || !connection.token.empty()) {
    request_.config = config;
    for (const auto& address : addresses) {
      auto shared = std::make_shared<client::EnvClient>(ClientOptionsFor(address, connection));
      for (int k = 0; k < envs_per_server; ++k) {
        auto slot = std::make_unique<RemoteSlot>();
        slot->client = shared;
        std::seed_seq seed{static_cast<std::uint32_t>(connection.retry_seed), static_cast<std::uint32_t>(connection.retry_seed >> 32),
                           static_cast<std::uint32_t>(slots_.size())};
        slot->jitter.seed(seed);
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
    return std::to_string(addresses_.size()) + " server(s) x " + std::to_string(envs_per_server_) + " instance(s)" +
           (secured_ ? " (secured)" : "");
  }

 private:
  void RunOne(const SlotCommand& command, RemoteSlot& slot, SlotOutcome& outcome) {
    const std::string address = slot.client->options().address;
    try {
      if (command.kind == SlotCommand::Kind::kReset) {
        if (!slot.env) {
          if (Clock::now() < slot.next_attempt) {
            outcome.error = "waiting to reconnect to " + address;
            return;
          }
          slot.client = std::make_shared<client::EnvClient>(slot.client->options());  // a fresh channel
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
      slot.delay = kFirstRetryDelay;
    } catch (const client::EnvClientError& error) {
      if (error.code() == client::RpcCode::kInvalidArgument) throw;  // a bad action is our bug
      if (error.code() == client::RpcCode::kUnauthenticated || error.code() == client::RpcCode::kPermissionDenied) {
        throw;  // a wrong token does not get better by retrying
      }
      outcome.error = error.what();
      const auto wait = std::chrono::milliseconds(
          std::uniform_int_distribution<std::int64_t>(slot.delay.count() / 2, slot.delay.count())(slot.jitter));
      spdlog::warn("slot {}: {}; retrying in {} ms", command.slot, error.what(), wait.count());
      slot.env.reset();
      slot.next_attempt = Clock::now() + wait;
      slot.delay = std::min(slot.delay * 2, kMaxRetryDelay);
    }
  }

  std::vector<std::string> addresses_;
  int envs_per_server_;
  bool secured_;
  client::EnvRequest request_;
  std::vector<std::unique_ptr<RemoteSlot>> slots_;
  sim::EnvSpec spec_;
};

}  // namespace

std::unique_ptr<VectorEnv> MakeRemoteVectorEnv(const sim::EnvConfig& config, const std::vector<std::string>& servers,
                                               int envs_per_server, const ServerConnection& connection) {
  if (servers.empty() || envs_per_server <= 0) {
    throw std::invalid_argument("--servers needs at least one server and --envs-per-server >= 1");
  }
  return std::make_unique<RemoteVectorEnv>(config, ExpandServerAddresses(servers), envs_per_server, connection);
}

}  // namespace sam::learner
