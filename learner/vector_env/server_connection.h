// How the learner reaches secured sam_env_servers: the token, TLS options, the reconnection
// delays, and the expansion of a host name into one server per address.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "server/client/env_client.h"

namespace sam::learner {

// How to reach secured servers, and how lost ones are retried.
struct ServerConnection {
  std::string token;  // sent as "authorization: Bearer <token>"; empty = none
  bool use_tls = false;
  std::string tls_root_cert_path;  // PEM of the CA or self-signed certificate; empty = system roots
  std::string tls_server_name;     // name the certificate must carry, instead of the address's host
  std::uint64_t retry_seed = 0;    // jitter of the reconnection delays
  // Seconds a unary call may take before its server counts as lost; empty = kDefaultCallTimeout_s.
  // A robot bridge's Reset waits for a person to set the table and its Step for the robot to
  // drive and the scene to settle, so it needs more than a simulator.
  std::optional<double> call_timeout_s;
};

inline constexpr double kDefaultCallTimeout_s = 20.0;
inline constexpr double kMinCallTimeout_s = 0.1;
inline constexpr double kMaxCallTimeout_s = 86400.0;

// The token to send: the contents of `token_file` without trailing whitespace when a file is
// given, else $SAM_TOKEN (likewise trimmed), else "". Throws std::invalid_argument naming the file
// when it cannot be read or holds no token.
std::string ResolveToken(const std::string& token_file);

// Client options for one server address: the token, TLS and the PEM read from
// tls_root_cert_path (throws std::invalid_argument naming the file when it cannot be read or holds
// no PEM certificate), with the call deadline of `connection` (20 s by default) and a 10 s connect
// deadline.
client::EnvClientOptions ClientOptionsFor(const std::string& address, const ServerConnection& connection);

// Reconnection delays: kFirstRetryDelay, doubling up to kMaxRetryDelay, each drawn uniformly
// from [delay / 2, delay] so that instances lost together do not retry together.
inline constexpr std::chrono::milliseconds kFirstRetryDelay{250};
inline constexpr std::chrono::milliseconds kMaxRetryDelay{1000};
// How long a Reset waits for a reconnection attempt before it gives its slot back (the attempt goes
// on, and a later Reset takes its result): the most a vector step waits for a lost server.
inline constexpr std::chrono::milliseconds kReconnectAttemptWait{100};

// "host:port" -> one "address:port" per resolved address (IPv4 preferred); literals unchanged. Throws
// std::invalid_argument for an entry client::ParseServerAddress refuses, std::runtime_error for a host
// that does not resolve.
std::vector<std::string> ExpandServerAddresses(const std::vector<std::string>& servers);

}  // namespace sam::learner
