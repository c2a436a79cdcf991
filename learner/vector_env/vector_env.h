// A fixed set of environment instances ("slots") stepped in parallel: in-process
// sam::sim::Environments on worker threads, or instances on remote sam_env_servers.
// The learner and the evaluator drive either through this interface.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/client/env_client.h"
#include "server/sim/config.h"
#include "server/sim/environment.h"

namespace sam::learner {

struct SlotCommand {
  enum class Kind { kReset, kStep };
  int slot = 0;
  Kind kind = Kind::kStep;
  int action = 0;          // kStep
  std::uint64_t seed = 0;  // kReset: the episode's seed
};

struct SlotOutcome {
  int slot = 0;
  SlotCommand::Kind kind = SlotCommand::Kind::kStep;
  bool ok = false;  // false: the instance was lost (server died); the slot must be reset again
  sim::Observation observation;
  sim::StepInfo info;  // kStep only
  std::string error;   // why not ok
};

class VectorEnv {
 public:
  virtual ~VectorEnv() = default;
  virtual int size() const = 0;
  virtual const sim::EnvSpec& spec() const = 0;
  // Runs every command (at most one per slot) in parallel; outcomes come back in command order.
  // A lost instance gives ok = false; the next kReset on that slot reconnects (with backoff)
  // and recreates it.
  virtual std::vector<SlotOutcome> Run(const std::vector<SlotCommand>& commands) = 0;
  // The true scene of a slot, for pictures; nullopt where the instance is remote.
  virtual std::optional<sim::SceneSnapshot> Scene(int slot) = 0;
  virtual std::string Describe() const = 0;  // "4 in-process instances", "2 servers x 2"
};

// `count` in-process instances of `config`.
std::unique_ptr<VectorEnv> MakeInProcessVectorEnv(const sim::EnvConfig& config, int count);

// How to reach secured servers, and how lost ones are retried.
struct ServerConnection {
  std::string token;               // sent as "authorization: Bearer <token>"; empty = none
  bool use_tls = false;
  std::string tls_root_cert_path;  // PEM of the CA or self-signed certificate; empty = system roots
  std::string tls_server_name;     // name the certificate must carry, instead of the address's host
  std::uint64_t retry_seed = 0;    // jitter of the reconnection delays
};

// The token to send: the contents of `token_file` without trailing whitespace when a file is
// given, else $SAM_TOKEN (likewise trimmed), else "". Throws std::runtime_error naming the file
// when it cannot be read or holds no token.
std::string ResolveToken(const std::string& token_file);

// Client options for one server address: the token, TLS and the PEM read from
// tls_root_cert_path (throws std::runtime_error naming the file when it cannot be read or holds
// no PEM certificate), with 20 s call and 10 s connect deadlines.
client::EnvClientOptions ClientOptionsFor(const std::string& address, const ServerConnection& connection);

// Reconnection delays: kFirstRetryDelay, doubling up to kMaxRetryDelay, each drawn uniformly
// from [delay / 2, delay] so that instances lost together do not retry together.
inline constexpr std::chrono::milliseconds kFirstRetryDelay{250};
inline constexpr std::chrono::milliseconds kMaxRetryDelay{1000};

// `envs_per_server` instances on each server. A host name that resolves to several addresses
// counts as one server per address. Throws std::runtime_error if no server can be reached, or
// naming the file when the TLS root certificate cannot be read.
std::unique_ptr<VectorEnv> MakeRemoteVectorEnv(const sim::EnvConfig& config, const std::vector<std::string>& servers,
                                               int envs_per_server, const ServerConnection& connection = {});

// "host:port" -> one "address:port" per resolved address (IPv4 preferred); literals unchanged. Throws
// std::invalid_argument for an entry client::ParseServerAddress refuses, std::runtime_error for a host
// that does not resolve.
std::vector<std::string> ExpandServerAddresses(const std::vector<std::string>& servers);

}  // namespace sam::learner
