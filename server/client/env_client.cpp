#include "server/client/env_client.h"

#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include <cctype>
#include <charconv>

#include "sam/v1/environment.grpc.pb.h"
#include "server/client/env_config_wire.h"
#include "server/client/proto_convert.h"
#include "server/tls/openssl_lifetime.h"

namespace sam::client {

EnvClientError::EnvClientError(RpcCode code, std::string rpc, std::string address, std::string server_message)
    : std::runtime_error(rpc + " to " + address + " failed: " + RpcCodeName(code) + ": " + server_message),
      code_(code),
      rpc_(std::move(rpc)),
      address_(std::move(address)),
      server_message_(std::move(server_message)) {}

namespace {

[[noreturn]] void ThrowStatus(const grpc::Status& status, const char* rpc, const std::string& address) {
  throw EnvClientError(static_cast<RpcCode>(status.error_code()), rpc, address, status.error_message());
}

std::shared_ptr<grpc::Channel> MakeChannel(const EnvClientOptions& options) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 20000);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 10000);
  args.SetMaxReceiveMessageSize(64 * 1024 * 1024);
  std::shared_ptr<grpc::ChannelCredentials> credentials;
  if (options.use_tls) {
    sam::tls::InitialiseOpenSslWithoutExitCleanup();
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = options.tls_root_certs_pem;
    credentials = grpc::SslCredentials(ssl);
    if (!options.tls_server_name_override.empty()) {
      args.SetSslTargetNameOverride(options.tls_server_name_override);
    }
  } else {
    credentials = grpc::InsecureChannelCredentials();
  }
  return grpc::CreateCustomChannel(options.address, credentials, args);
}

}  // namespace

class EnvClient::Impl {
 public:
  explicit Impl(EnvClientOptions options)
      : options_(std::move(options)), channel_(MakeChannel(options_)), stub_(v1::Environment::NewStub(channel_)) {}

  void Prepare(grpc::ClientContext* context, bool with_deadline) const {
    if (with_deadline) context->set_deadline(std::chrono::system_clock::now() + options_.call_timeout);
    if (!options_.token.empty()) context->AddMetadata("authorization", "Bearer " + options_.token);
  }

  template <typename Request, typename Response, typename Method>
  Response Call(const char* rpc, Method method, const Request& request) {
    grpc::ClientContext context;
    Prepare(&context, /*with_deadline=*/true);
    Response response;
    grpc::Status status = ((*stub_).*method)(&context, request, &response);
    if (!status.ok()) ThrowStatus(status, rpc, options_.address);
    return response;
  }

  EnvClientOptions options_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Environment::Stub> stub_;
};

EnvClient::EnvClient(EnvClientOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
EnvClient::~EnvClient() = default;

const EnvClientOptions& EnvClient::options() const { return impl_->options_; }

void EnvClient::Connect() {
  const auto deadline = std::chrono::system_clock::now() + impl_->options_.connect_timeout;
  if (!impl_->channel_->WaitForConnected(deadline)) {
    throw EnvClientError(RpcCode::kUnavailable, "Connect", impl_->options_.address,
                         "no connection within " + std::to_string(impl_->options_.connect_timeout.count()) + " ms");
  }
}

ServerInfo EnvClient::GetServerInfo() {
  auto response =
      impl_->Call<v1::GetServerInfoRequest, v1::GetServerInfoResponse>("GetServerInfo",
                                                                       &v1::Environment::Stub::GetServerInfo,
                                                                       v1::GetServerInfoRequest());
  ServerInfo info;
  info.server_version = response.server_version();
  info.protocol_version = static_cast<int>(response.protocol_version());
  info.env_names.assign(response.env_names().begin(), response.env_names().end());
  info.default_env_name = response.default_env_name();
  info.max_envs = static_cast<int>(response.max_envs());
  info.envs_in_use = static_cast<int>(response.envs_in_use());
  return info;
}

CreatedEnv EnvClient::CreateEnv(const EnvRequest& request) {
  v1::CreateEnvRequest wire;
  if (request.config) *wire.mutable_config() = wire::EnvConfigRequest(*request.config);
  wire.mutable_config()->set_env_name(request.env_name);
  try {
    for (const auto& [key, value] : request.overrides) wire::SetProtoFieldFromText(wire.mutable_config(), key, value);
  } catch (const sim::ConfigError& error) {
    throw EnvClientError(RpcCode::kInvalidArgument, "CreateEnv", impl_->options_.address, error.what());
  }
  if (request.seed) wire.set_seed(*request.seed);
  auto response =
      impl_->Call<v1::CreateEnvRequest, v1::CreateEnvResponse>("CreateEnv", &v1::Environment::Stub::CreateEnv, wire);
  CreatedEnv created;
  created.env_id = response.env_id();
  try {
    created.spec = wire::SpecFromProto(response.spec());
  } catch (const std::invalid_argument& error) {
    throw EnvClientError(RpcCode::kDataLoss, "CreateEnv", impl_->options_.address, error.what());
  }
  return created;
}

sim::Observation EnvClient::Reset(const std::string& env_id, std::optional<std::uint64_t> seed) {
  sim::Observation observation;
  Reset(env_id, seed, observation);
  return observation;
}

sim::StepResult EnvClient::Step(const std::string& env_id, int action) {
  sim::StepResult result;
  Step(env_id, action, result);
  return result;
}

void EnvClient::Reset(const std::string& env_id, std::optional<std::uint64_t> seed, sim::Observation& into) {
  v1::ResetRequest wire;
  wire.set_env_id(env_id);
  if (seed) wire.set_seed(*seed);
  auto response = impl_->Call<v1::ResetRequest, v1::ResetResponse>("Reset", &v1::Environment::Stub::Reset, wire);
  try {
    wire::ObservationFromProto(response.observation(), into);
  } catch (const std::invalid_argument& error) {
    throw EnvClientError(RpcCode::kDataLoss, "Reset", impl_->options_.address, error.what());
  }
}

void EnvClient::Step(const std::string& env_id, int action, sim::StepResult& into) {
  v1::StepRequest wire;
  wire.set_env_id(env_id);
  wire.set_action(action);
  auto response = impl_->Call<v1::StepRequest, v1::StepResponse>("Step", &v1::Environment::Stub::Step, wire);
  try {
    wire::StepResultFromProto(response, into);
  } catch (const std::invalid_argument& error) {
    throw EnvClientError(RpcCode::kDataLoss, "Step", impl_->options_.address, error.what());
  }
}

void EnvClient::CloseEnv(const std::string& env_id) {
  v1::CloseEnvRequest wire;
  wire.set_env_id(env_id);
  impl_->Call<v1::CloseEnvRequest, v1::CloseEnvResponse>("CloseEnv", &v1::Environment::Stub::CloseEnv, wire);
}

sim::SceneSnapshot EnvClient::GetScene(const std::string& env_id, std::string* camera_view_png) {
  v1::GetSceneRequest wire;
  wire.set_env_id(env_id);
  auto response =
      impl_->Call<v1::GetSceneRequest, v1::GetSceneResponse>("GetScene", &v1::Environment::Stub::GetScene, wire);
  if (camera_view_png) *camera_view_png = response.camera_view_png();
  return wire::SceneFromProto(response);
}

// --- StepStream ------------------------------------------------------------------------------

class EnvClient::StepStream::Impl {
 public:
  std::string address;
  std::string env_id;
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReaderWriter<v1::StepRequest, v1::StepResponse>> stream;
  // Reused from step to step, so neither the wire message's bytes nor the result reallocate.
  v1::StepRequest request;
  v1::StepResponse response;
  sim::StepResult result;
  bool finished = false;

  [[noreturn]] void FinishAndThrow() {
    finished = true;
    grpc::Status status = stream->Finish();
    if (status.ok()) {
      status = grpc::Status(grpc::StatusCode::UNAVAILABLE, "stream ended without a response");
    }
    ThrowStatus(status, "StepStream", address);
  }
};

EnvClient::StepStream::StepStream(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

EnvClient::StepStream::~StepStream() {
  if (impl_->finished) return;
  try {
    Finish();
  } catch (const EnvClientError& error) {
    spdlog::warn("{}", error.what());
  }
}

const sim::StepResult& EnvClient::StepStream::Step(int action) {
  if (impl_->finished) {
    throw EnvClientError(RpcCode::kFailedPrecondition, "StepStream", impl_->address,
                         "the stream for env_id '" + impl_->env_id + "' is already finished");
  }
  impl_->request.set_env_id(impl_->env_id);
  impl_->request.set_action(action);
  if (!impl_->stream->Write(impl_->request)) impl_->FinishAndThrow();
  if (!impl_->stream->Read(&impl_->response)) impl_->FinishAndThrow();
  try {
    wire::StepResultFromProto(impl_->response, impl_->result);
    return impl_->result;
  } catch (const std::invalid_argument& error) {
    throw EnvClientError(RpcCode::kDataLoss, "StepStream", impl_->address, error.what());
  }
}

void EnvClient::StepStream::Finish() {
  if (impl_->finished) return;
  impl_->finished = true;
  impl_->stream->WritesDone();
  grpc::Status status = impl_->stream->Finish();
  if (!status.ok()) ThrowStatus(status, "StepStream", impl_->address);
}

std::unique_ptr<EnvClient::StepStream> EnvClient::OpenStepStream(const std::string& env_id) {
  auto stream_impl = std::make_unique<StepStream::Impl>();
  stream_impl->address = impl_->options_.address;
  stream_impl->env_id = env_id;
  impl_->Prepare(&stream_impl->context, /*with_deadline=*/false);
  stream_impl->stream = impl_->stub_->StepStream(&stream_impl->context);
  return std::unique_ptr<StepStream>(new StepStream(std::move(stream_impl)));
}

// --- RemoteEnvironment -----------------------------------------------------------------------

RemoteEnvironment::RemoteEnvironment(std::shared_ptr<EnvClient> client, const EnvRequest& request)
    : client_(std::move(client)) {
  CreatedEnv created = client_->CreateEnv(request);
  env_id_ = std::move(created.env_id);
  spec_ = std::move(created.spec);
}

RemoteEnvironment::~RemoteEnvironment() {
  try {
    Close();
  } catch (const EnvClientError& error) {
    spdlog::warn("closing remote env {}: {}", env_id_, error.what());
  }
}

const std::string& RemoteEnvironment::address() const { return client_->options().address; }

const sim::Observation& RemoteEnvironment::Reset(std::optional<std::uint64_t> seed) {
  client_->Reset(env_id_, seed, result_.observation);
  result_.info = sim::StepInfo{};
  return result_.observation;
}

const sim::StepResult& RemoteEnvironment::Step(int action) {
  client_->Step(env_id_, action, result_);
  return result_;
}

void RemoteEnvironment::Close() {
  if (closed_) return;
  closed_ = true;
  client_->CloseEnv(env_id_);
}

// --- Server lists ----------------------------------------------------------------------------

ServerAddress ParseServerAddress(const std::string& text) {
  std::string entry = text;
  while (!entry.empty() && std::isspace(static_cast<unsigned char>(entry.front()))) entry.erase(0, 1);
  while (!entry.empty() && std::isspace(static_cast<unsigned char>(entry.back()))) entry.pop_back();
  const std::size_t colon = entry.rfind(':');
  int port = 0;
  const char* port_begin = entry.data() + (colon == std::string::npos ? 0 : colon + 1);
  const char* port_end = entry.data() + entry.size();
  const auto parsed = std::from_chars(port_begin, port_end, port);
  if (colon == std::string::npos || colon == 0 || parsed.ec != std::errc() || parsed.ptr != port_end || port < 1 ||
      port > 65535) {
    throw std::invalid_argument("server address '" + entry + "' is not host:port with a port in [1, 65535]");
  }
  return ServerAddress{entry.substr(0, colon), port};
}

std::vector<std::string> ParseServerList(const std::string& comma_separated) {
  std::vector<std::string> servers;
  std::size_t start = 0;
  while (start <= comma_separated.size()) {
    std::size_t end = comma_separated.find(',', start);
    if (end == std::string::npos) end = comma_separated.size();
    try {
      const ServerAddress address = ParseServerAddress(comma_separated.substr(start, end - start));
      servers.push_back(address.host + ":" + std::to_string(address.port));
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(std::string(error.what()) + " (in the server list '" + comma_separated + "')");
    }
    start = end + 1;
  }
  return servers;
}

}  // namespace sam::client
