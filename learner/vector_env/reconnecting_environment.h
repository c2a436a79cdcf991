// A remote instance that outlives its server. An instance lives on the server that created it,
// so a lost server loses it: the failing call throws InstanceLostError, and a later Reset makes
// a new instance (through `reconnect`, on a fresh channel so that gRPC's own connection backoff,
// which grows to minutes, never holds back a server that is back), but not before a delay that
// starts at kFirstRetryDelay and doubles up to kMaxRetryDelay, each drawn from
// [delay / 2, delay] so that instances lost together do not retry together. Until then Reset
// and Step throw InstanceLostError at once.
// An attempt runs on a thread of its own: Reset waits for it at most kReconnectAttemptWait and
// otherwise throws InstanceLostError, and a later Reset takes its result. A server that is gone
// (an address nobody answers, where connecting takes the whole 10 s connect deadline) so holds
// back the other slots of a vector step by at most kReconnectAttemptWait per attempt, not 10 s.
// Destroying the wrapper waits for an attempt in flight (at most the connect and call deadlines).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "server/client/env_client.h"
#include "server/concurrency/steady_now.h"
#include "server/sim/environment_interface.h"

namespace sam::learner {

class ReconnectingEnvironment : public sim::EnvironmentInterface {
 public:
  // Makes a new instance; throws client::EnvClientError when its server cannot be reached.
  using Reconnect = std::function<std::unique_ptr<sim::EnvironmentInterface>()>;

  // `first`: the instance made at start (its spec is this one's). `slot` names the slot in log
  // lines and, with `retry_seed`, seeds the jitter.
  ReconnectingEnvironment(std::unique_ptr<sim::EnvironmentInterface> first, Reconnect reconnect, std::string address,
                          int slot, std::uint64_t retry_seed, SteadyNow now = SteadyClock::now);

  const sim::EnvSpec& spec() const override { return spec_; }
  // Throws InstanceLostError while lost; client::EnvClientError for a bad action
  // (INVALID_ARGUMENT) or a refused token (UNAUTHENTICATED, PERMISSION_DENIED): retrying would
  // not help.
  const sim::Observation& Reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  const sim::StepResult& Step(int action) override;
  // The instance's scene, for a video; nullopt while lost, where the instance has none, or when the
  // call fails (a missing video frame is not worth losing the instance).
  std::optional<sim::SceneSnapshot> Scene() const override;

 private:
  // Drops the instance, schedules the next attempt; the error to throw.
  [[noreturn]] void Lose(const client::EnvClientError& error);

  std::unique_ptr<sim::EnvironmentInterface> instance_;  // null while lost
  Reconnect reconnect_;
  std::future<std::unique_ptr<sim::EnvironmentInterface>> attempt_;  // valid while an attempt runs
  std::string address_;
  int slot_;
  sim::EnvSpec spec_;
  SteadyNow now_;  // for the retry delays
  SteadyClock::time_point next_attempt_;
  std::chrono::milliseconds delay_;
  std::mt19937_64 jitter_;
};

}  // namespace sam::learner
