#include "server/service/environment_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "server/client/proto_convert.h"
#include "server/service/config_from_proto.h"
#include "server/service/service_errors.h"
#include "server/service/status_from_exception.h"
#include "server/sim/config.h"
#include "server/sim/environment.h"

#ifndef SAM_VERSION
#define SAM_VERSION "unknown"
#endif

namespace sam::service {

const char* ServerVersion() { return SAM_VERSION; }

namespace {

int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  if (threads < 0) throw std::invalid_argument("threads must be >= 0 (0 = one per core); got " + std::to_string(threads));
  return std::max(1u, std::thread::hardware_concurrency());
}

const std::string& CheckedDefaultEnvName(const std::string& name) {
  sim::PresetConfig(name);  // throws ConfigError listing the presets
  return name;
}

void RequireEnvId(const std::string& env_id, const char* rpc) {
  if (env_id.empty()) {
    throw BadRequestError(std::string(rpc) + ": env_id is empty; pass the env_id that CreateEnv returned");
  }
}

const char* CodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::NOT_FOUND: return "NOT_FOUND";
    case grpc::StatusCode::INVALID_ARGUMENT: return "INVALID_ARGUMENT";
    case grpc::StatusCode::FAILED_PRECONDITION: return "FAILED_PRECONDITION";
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::UNAUTHENTICATED: return "UNAUTHENTICATED";
    case grpc::StatusCode::UNAVAILABLE: return "UNAVAILABLE";
    case grpc::StatusCode::INTERNAL: return "INTERNAL";
    default: return "status";
  }
}

}  // namespace

EnvironmentService::EnvironmentService(const EnvServiceOptions& options)
    : options_(options),
      pool_(ResolveThreads(options.threads)),
      registry_(options.max_envs, pool_.num_workers()) {
  CheckedDefaultEnvName(options_.default_env_name);
}

EnvironmentService::~EnvironmentService() { CloseAll(); }

grpc::Status EnvironmentService::CheckToken(const grpc::ServerContext* context) const {
  if (options_.token.empty()) return grpc::Status::OK;
  const auto& metadata = context->client_metadata();
  auto found = metadata.find("authorization");
  if (found == metadata.end()) {
    return {grpc::StatusCode::UNAUTHENTICATED,
            "missing 'authorization' metadata: this server requires 'authorization: Bearer <token>'"};
  }
  const std::string_view value(found->second.data(), found->second.size());
  const std::string expected = "Bearer " + options_.token;
  // Compare every byte so the time taken does not reveal the matching prefix length.
  bool equal = value.size() == expected.size();
  unsigned char difference = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    difference |= static_cast<unsigned char>(expected[i] ^ (i < value.size() ? value[i] : 0));
  }
  if (!equal || difference != 0) {
    return {grpc::StatusCode::UNAUTHENTICATED,
            "wrong 'authorization' metadata (" + std::to_string(value.size()) +
                " bytes): expected 'Bearer <token>' with the server's --token"};
  }
  return grpc::Status::OK;
}

template <typename Body>
grpc::Status EnvironmentService::Handle(const char* rpc, const grpc::ServerContext* context, Body&& body) {
  grpc::Status status = CheckToken(context);
  if (status.ok()) {
    try {
      body();
      return grpc::Status::OK;
    } catch (...) {
      status = StatusFromCurrentException();
    }
  }
  const std::string peer = context->peer();
  if (status.error_code() == grpc::StatusCode::INTERNAL) {
    spdlog::error("{} from {}: {}: {}", rpc, peer, CodeName(status.error_code()), status.error_message());
  } else {
    spdlog::warn("{} from {}: {}: {}", rpc, peer, CodeName(status.error_code()), status.error_message());
  }
  return status;
}

grpc::Status EnvironmentService::GetServerInfo(grpc::ServerContext* context, const v1::GetServerInfoRequest*,
                                               v1::GetServerInfoResponse* response) {
  return Handle("GetServerInfo", context, [&] {
    response->set_server_version(ServerVersion());
    response->set_protocol_version(kProtocolVersion);
    for (const std::string& name : sim::PresetNames()) response->add_env_names(name);
    response->set_default_env_name(options_.default_env_name);
    response->set_max_envs(static_cast<std::uint32_t>(registry_.max_envs()));
    response->set_envs_in_use(static_cast<std::uint32_t>(registry_.size()));
  });
}

grpc::Status EnvironmentService::CreateEnv(grpc::ServerContext* context, const v1::CreateEnvRequest* request,
                                           v1::CreateEnvResponse* response) {
  return Handle("CreateEnv", context, [&] {
    WorkGuard work(*this);
    DoCreate(*request, response);
  });
}

grpc::Status EnvironmentService::Reset(grpc::ServerContext* context, const v1::ResetRequest* request,
                                       v1::ResetResponse* response) {
  return Handle("Reset", context, [&] {
    WorkGuard work(*this);
    DoReset(*request, response);
  });
}

grpc::Status EnvironmentService::Step(grpc::ServerContext* context, const v1::StepRequest* request,
                                      v1::StepResponse* response) {
  return Handle("Step", context, [&] {
    WorkGuard work(*this);
    DoStep(*request, response);
  });
}

grpc::Status EnvironmentService::CloseEnv(grpc::ServerContext* context, const v1::CloseEnvRequest* request,
                                          v1::CloseEnvResponse*) {
  return Handle("CloseEnv", context, [&] {
    WorkGuard work(*this);
    DoClose(*request);
  });
}

EnvironmentService::WorkGuard::WorkGuard(EnvironmentService& service) : service_(service) {
  std::lock_guard lock(service_.work_mutex_);
  if (service_.draining_) {
    throw ShuttingDownError("the server is shutting down and takes no new work; use another server");
  }
  ++service_.work_running_;
}

EnvironmentService::WorkGuard::~WorkGuard() {
  std::lock_guard lock(service_.work_mutex_);
  if (--service_.work_running_ == 0) service_.work_done_.notify_all();
}

bool EnvironmentService::DrainWork(std::chrono::milliseconds grace) {
  std::unique_lock lock(work_mutex_);
  draining_ = true;
  return work_done_.wait_for(lock, grace, [&] { return work_running_ == 0; });
}

grpc::Status EnvironmentService::StepStream(
    grpc::ServerContext* context, grpc::ServerReaderWriter<v1::StepResponse, v1::StepRequest>* stream) {
  return Handle("StepStream", context, [&] {
    v1::StepRequest request;
    std::string bound_env_id;
    v1::StepResponse response;
    while (stream->Read(&request)) {
      if (bound_env_id.empty()) {
        RequireEnvId(request.env_id(), "StepStream");
        bound_env_id = request.env_id();
      } else if (request.env_id() != bound_env_id) {
        throw BadRequestError("StepStream drives one instance: this stream is bound to env_id '" +
                              bound_env_id + "' but a request names '" + request.env_id() + "'");
      }
      response.Clear();
      {
        WorkGuard work(*this);  // a draining server ends the stream here with UNAVAILABLE
        DoStep(request, &response);
      }
      if (!stream->Write(response)) return;  // client went away
    }
  });
}

void EnvironmentService::DoCreate(const v1::CreateEnvRequest& request, v1::CreateEnvResponse* response) {
  const std::optional<std::uint64_t> seed =
      request.has_seed() ? std::optional<std::uint64_t>(request.seed()) : std::nullopt;
  const sim::EnvConfig config = BuildEnvConfig(request.config(), seed, options_.default_env_name);
  const std::string env_name =
      request.config().env_name().empty() ? options_.default_env_name : request.config().env_name();

  const int worker_index = registry_.Reserve();
  auto instance = std::make_shared<EnvInstance>();
  instance->worker_index = worker_index;
  instance->env_name = env_name;
  try {
    pool_.Submit(worker_index, [&instance, &config] {
           instance->environment = std::make_unique<sim::Environment>(config);
           instance->spec = instance->environment->spec();
         }).get();
  } catch (...) {
    registry_.CancelReservation(worker_index);
    if (instance->environment) DestroyOnWorker(instance);
    throw;
  }
  registry_.Insert(instance);

  response->set_env_id(instance->env_id);
  wire::SpecToProto(instance->spec, response->mutable_spec());
  EnvConfigToProto(config, response->mutable_config());
  response->mutable_config()->set_env_name(env_name);
  spdlog::info("created {} ({}, seed {}, {} actions) on worker {}; {} of {} instances in use",
               instance->env_id, env_name,
               config.random_seed ? std::to_string(*config.random_seed) : std::string("default"),
               instance->spec.num_actions, worker_index, registry_.size(), registry_.max_envs());
}

void EnvironmentService::DoReset(const v1::ResetRequest& request, v1::ResetResponse* response) {
  RequireEnvId(request.env_id(), "Reset");
  const auto lease = registry_.Acquire(request.env_id());
  EnvInstance& instance = **lease;
  const std::optional<std::uint64_t> seed =
      request.has_seed() ? std::optional<std::uint64_t>(request.seed()) : std::nullopt;
  pool_.Submit(instance.worker_index, [&instance, seed, response] {
         if (!instance.environment) throw UnknownEnvError("env_id '" + instance.env_id + "' was closed");
         const sim::Observation& observation = instance.environment->Reset(seed);
         wire::ObservationToProto(observation, response->mutable_observation());
         wire::StepInfoToProto(sim::StepInfo{}, response->mutable_info());
       }).get();
}

void EnvironmentService::DoStep(const v1::StepRequest& request, v1::StepResponse* response) {
  RequireEnvId(request.env_id(), "Step");
  const auto lease = registry_.Acquire(request.env_id());
  EnvInstance& instance = **lease;
  const std::int64_t action = request.action();
  if (action < 0 || action >= instance.spec.num_actions) {
    throw sim::InvalidActionError("action " + std::to_string(action) + " is outside [0, " +
                                  std::to_string(instance.spec.num_actions) + ") for env_id '" +
                                  instance.env_id + "'");
  }
  pool_.Submit(instance.worker_index, [&instance, action, response] {
         if (!instance.environment) throw UnknownEnvError("env_id '" + instance.env_id + "' was closed");
         const auto start = std::chrono::steady_clock::now();
         const sim::StepResult result = instance.environment->Step(static_cast<int>(action));
         response->set_server_step_ms(
             std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
         wire::StepResultToProto(result, response);
       }).get();
  steps_total_.fetch_add(1, std::memory_order_relaxed);
}

void EnvironmentService::DoClose(const v1::CloseEnvRequest& request) {
  RequireEnvId(request.env_id(), "CloseEnv");
  const std::shared_ptr<EnvInstance> instance = registry_.Remove(request.env_id());
  DestroyOnWorker(instance);
  spdlog::info("closed {} ({}); {} of {} instances in use", instance->env_id, instance->env_name,
               registry_.size(), registry_.max_envs());
}

void EnvironmentService::DestroyOnWorker(const std::shared_ptr<EnvInstance>& instance) {
  // Queued behind the instance's in-flight work, on the thread that built it.
  pool_.Submit(instance->worker_index, [instance] { instance->environment.reset(); }).get();
}

int EnvironmentService::CloseIdle(std::chrono::steady_clock::duration idle_timeout) {
  const auto removed = registry_.RemoveIdle(idle_timeout);
  for (const auto& instance : removed) {
    DestroyOnWorker(instance);
    spdlog::info("closed {} ({}) after {:.1f} s idle; {} of {} instances in use", instance->env_id,
                 instance->env_name, std::chrono::duration<double>(idle_timeout).count(),
                 registry_.size(), registry_.max_envs());
  }
  return static_cast<int>(removed.size());
}

int EnvironmentService::CloseAll() {
  const auto removed = registry_.RemoveAll();
  for (const auto& instance : removed) {
    DestroyOnWorker(instance);
    spdlog::info("closed {} ({}) at shutdown", instance->env_id, instance->env_name);
  }
  return static_cast<int>(removed.size());
}

}  // namespace sam::service
