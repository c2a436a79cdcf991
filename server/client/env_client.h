// A C++ client for the sam.v1.Environment gRPC service (sam_env_server).
//
// EnvClient talks to one server: create, reset, step and close any number of instances on it.
// RemoteEnvironment owns one instance on one server and closes it when destroyed; it has the
// same Reset/Step shape as the in-process sam::sim::Environment, so an actor can drive either.
//
// Every call has a deadline (EnvClientOptions::call_timeout) and throws EnvClientError on any
// failure; the error carries the gRPC status code, the RPC name and the server's message.
// EnvClient is thread-safe (calls on one client may run from many threads at once);
// a RemoteEnvironment must be used by one thread at a time, like a sim::Environment.
//
// The public types here are the simulation's own plain structs (server/sim/environment.h,
// header-only), so users of this header never see generated protobuf types.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "server/client/rpc_code.h"
#include "server/sim/environment.h"

namespace sam::client {

// A failed RPC. what() reads "<rpc> to <address> failed: <CODE>: <server message>".
class EnvClientError : public std::runtime_error {
 public:
  EnvClientError(RpcCode code, std::string rpc, std::string address, std::string server_message);
  RpcCode code() const { return code_; }
  const std::string& rpc() const { return rpc_; }
  const std::string& address() const { return address_; }
  const std::string& server_message() const { return server_message_; }

 private:
  RpcCode code_;
  std::string rpc_;
  std::string address_;
  std::string server_message_;
};

struct EnvClientOptions {
  std::string address = "127.0.0.1:50051";           // host:port
  std::chrono::milliseconds call_timeout{30000};     // deadline of each unary call
  std::chrono::milliseconds connect_timeout{10000};  // Connect() waits this long for the channel
  std::string token;                                 // sent as "authorization: Bearer <token>" when not empty
  bool use_tls = false;
  std::string tls_root_certs_pem;        // PEM of the CA / self-signed cert; empty = system roots
  std::string tls_server_name_override;  // e.g. "localhost" when the cert names another host
};

// What the server says about itself (GetServerInfo).
struct ServerInfo {
  std::string server_version;
  int protocol_version = 0;
  std::vector<std::string> env_names;  // presets it can host
  std::string default_env_name;        // what an empty config means (--env)
  int max_envs = 0;                    // capacity
  int envs_in_use = 0;
};

// How to build an instance: a preset name (empty = the server's --env default), then `config`
// (every knob), then overrides by config key ("num_cubes" -> "5", "fixed_step_size" -> "null",
// ...) in order, with the same names and text form as sam::sim::SetConfigValue. The client
// sends knobs as typed sam.v1.EnvConfig fields (wire::EnvConfigRequest), and an override with
// an unknown key or a bad value fails CreateEnv with INVALID_ARGUMENT before anything is sent.
struct EnvRequest {
  std::string env_name;
  std::vector<std::pair<std::string, std::string>> overrides;
  std::optional<std::uint64_t> seed;                    // seeds the instance's generator (else the config's)
  std::optional<sim::EnvConfig> config = std::nullopt;  // exactly this config, whatever the server's presets
};

struct CreatedEnv {
  std::string env_id;
  sim::EnvSpec spec;
};

class EnvClient {
 public:
  explicit EnvClient(EnvClientOptions options);
  ~EnvClient();
  EnvClient(const EnvClient&) = delete;
  EnvClient& operator=(const EnvClient&) = delete;

  const EnvClientOptions& options() const;

  // Waits up to connect_timeout for the channel to be ready; throws EnvClientError
  // (UNAVAILABLE or DEADLINE_EXCEEDED) naming the address otherwise. Optional: the first call
  // connects anyway.
  void Connect();

  ServerInfo GetServerInfo();
  CreatedEnv CreateEnv(const EnvRequest& request);
  sim::Observation Reset(const std::string& env_id, std::optional<std::uint64_t> seed = std::nullopt);
  sim::StepResult Step(const std::string& env_id, int action);
  // The same, parsed straight into a caller's buffer (its capacity reused): what a caller that
  // steps in a loop uses. On an error `into` is unchanged.
  void Reset(const std::string& env_id, std::optional<std::uint64_t> seed, sim::Observation& into);
  void Step(const std::string& env_id, int action, sim::StepResult& into);
  void CloseEnv(const std::string& env_id);
  // The scene from above (FAILED_PRECONDITION before the instance's first Reset). With
  // `camera_view_png`, also the PNG of a robot bridge's camera view there (empty for the simulator).
  sim::SceneSnapshot GetScene(const std::string& env_id, std::string* camera_view_png = nullptr);

  // Opens the bidirectional StepStream for one instance: one request, one response, in order.
  class StepStream {
   public:
    ~StepStream();  // half-closes and finishes the stream
    StepStream(const StepStream&) = delete;
    StepStream& operator=(const StepStream&) = delete;
    // The result is the stream's own buffer, valid until its next Step.
    const sim::StepResult& Step(int action);
    // Ends the stream; throws EnvClientError when the server ended it with an error.
    void Finish();

   private:
    friend class EnvClient;
    class Impl;
    explicit StepStream(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
  };
  // The stream has no deadline (it lives as long as the instance is driven); the channel's
  // keepalive pings end it with UNAVAILABLE when the server goes away.
  std::unique_ptr<StepStream> OpenStepStream(const std::string& env_id);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// One instance on one server, closed (best effort, errors logged not thrown) on destruction.
class RemoteEnvironment : public sim::EnvironmentInterface {
 public:
  RemoteEnvironment(std::shared_ptr<EnvClient> client, const EnvRequest& request);
  ~RemoteEnvironment() override;
  RemoteEnvironment(const RemoteEnvironment&) = delete;
  RemoteEnvironment& operator=(const RemoteEnvironment&) = delete;

  const std::string& env_id() const { return env_id_; }
  const sim::EnvSpec& spec() const override { return spec_; }
  const std::string& address() const;

  const sim::Observation& Reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  // Throws EnvClientError: INVALID_ARGUMENT for a bad action, FAILED_PRECONDITION before the
  // first Reset or after done. The response is parsed straight into the held result.
  const sim::StepResult& Step(int action) override;
  const sim::Observation& observation() const { return result_.observation; }
  // The instance's scene from above (EnvClient::GetScene): for videos of remote episodes. Throws
  // EnvClientError (FAILED_PRECONDITION before the first Reset).
  std::optional<sim::SceneSnapshot> Scene() const override { return client_->GetScene(env_id_); }
  void Close();  // idempotent

 private:
  std::shared_ptr<EnvClient> client_;
  std::string env_id_;
  sim::EnvSpec spec_;
  sim::StepResult result_;  // the last Reset's observation or Step's result, returned by reference
  bool closed_ = false;
};

// A server's address as every main takes it: host:port, the host a name, an IPv4 address or a
// bracketed IPv6 one ("[::1]"), the port in [1, 65535].
struct ServerAddress {
  std::string host;
  int port = 0;
};

// "a:50051" -> {"a", 50051}; surrounding whitespace is dropped. Throws std::invalid_argument naming
// the text and what is allowed.
ServerAddress ParseServerAddress(const std::string& text);

// "a:50051,b:50051" -> {"a:50051", "b:50051"}, each entry checked by ParseServerAddress; throws
// std::invalid_argument naming a bad entry and the list.
std::vector<std::string> ParseServerList(const std::string& comma_separated);

}  // namespace sam::client
