// Helpers shared by the server tests: a real EnvServer on a free loopback port, a client for
// it, and raw calls for the standard gRPC services.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>
#include <vector>

#include "server/client/env_client.h"
#include "server/service/env_server.h"

namespace sam::testing {

inline service::EnvServerOptions TestServerOptions() {
  service::EnvServerOptions options;
  options.host = "127.0.0.1";
  options.port = 0;
  options.service.default_env_name = "SmallEmpty";
  options.service.max_envs = 32;
  options.service.threads = 2;
  options.stats_interval = std::chrono::milliseconds(0);
  return options;
}

inline std::unique_ptr<service::EnvServer> StartServer(const service::EnvServerOptions& options = TestServerOptions()) {
  return std::make_unique<service::EnvServer>(options);
}

inline std::shared_ptr<client::EnvClient> ClientFor(const service::EnvServer& server, std::string token = "") {
  client::EnvClientOptions options;
  options.address = server.address();
  options.token = std::move(token);
  options.call_timeout = std::chrono::milliseconds(30000);
  return std::make_shared<client::EnvClient>(options);
}

// The code of the EnvClientError `call` throws; kOk when it does not throw.
template <typename Call>
client::RpcCode CodeOf(Call&& call) {
  try {
    call();
  } catch (const client::EnvClientError& error) {
    return error.code();
  }
  return client::RpcCode::kOk;
}

// A unary call with raw request bytes to any method ("/package.Service/Method").
grpc::Status RawUnaryCall(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                          const std::string& request_bytes, std::string* response_bytes);
// A bidirectional stream call that writes one raw message and reads one reply.
grpc::Status RawStreamOneMessage(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                                 const std::string& request_bytes, std::string* response_bytes);
// The same for a sequence: writes each message and reads its reply, stopping at the first that
// fails; returns the stream's final status and appends the replies read to `responses`.
grpc::Status RawStreamMessages(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                               const std::vector<std::string>& requests, std::vector<std::string>* responses,
                               const std::string& token = "");

}  // namespace sam::testing
