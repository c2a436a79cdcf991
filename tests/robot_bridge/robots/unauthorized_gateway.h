// The robot's gateway as a client with a wrong token meets it: TLS with the robot's certificate,
// HTTP/2 (ALPN h2), and every request answered with a plain HTTP 401 (text, no gRPC status)
// before any gRPC runs: the real gateway checks the token in its HTTP handler, in front of its
// gRPC service. A minimal HTTP/2 server on loopback, one thread per connection.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "tests/robot_bridge/robots/self_signed_certificate.h"

namespace sam::bridge::testing {

class UnauthorizedGateway {
 public:
  // Throws std::runtime_error when it cannot listen or load `tls`.
  explicit UnauthorizedGateway(const CertificateAndKey& tls);
  ~UnauthorizedGateway();
  UnauthorizedGateway(const UnauthorizedGateway&) = delete;
  UnauthorizedGateway& operator=(const UnauthorizedGateway&) = delete;

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  int requests_answered() const { return requests_answered_.load(); }

 private:
  struct Tls;
  void Accept();
  void Serve(int connection_fd);

  std::unique_ptr<Tls> tls_;
  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> closing_{false};
  std::atomic<int> requests_answered_{0};
  std::mutex connections_mutex_;
  std::vector<int> connection_fds_;  // guarded by connections_mutex_
  std::vector<std::thread> connections_;
  std::thread acceptor_;
};

}  // namespace sam::bridge::testing
