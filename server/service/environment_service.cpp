#include "server/service/environment_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <future>
#include <thread>

#include "server/client/proto_convert.h"
#include "server/client/rpc_code.h"
#include "server/service/service_errors.h"
#include "server/service/status_from_exception.h"
#include "server/service/step_stream_reactor.h"
#include "server/sim/config.h"
#include "server/sim/environment.h"
#include "server/sim/text_values.h"

#ifndef SAM_VERSION
#define SAM_VERSION "unknown"
#endif

namespace sam::service {

const char* ServerVersion() { return SAM_VERSION; }

namespace {

int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  if (threads < 0)
    throw std::invalid_argument("threads must be >= 0 (0 = one per core); got " + std::to_string(threads));
  return std::max(1u, std::thread::hardware_concurrency());
}

void CheckDefaultEnvName(const std::string& name, const InstanceFactory& factory) {
  const std::vector<std::string> names = factory.EnvNames();
  if (std::find(names.begin(), names.end(), name) != names.end()) return;
  std::string allowed;
  for (const auto& known : names) allowed += (allowed.empty() ? "" : ", ") + known;
  throw sim::ConfigError("default env name '" + name + "' is not one this server serves; allowed: " + allowed);
}

AccessTokens MakeTokens(const EnvServiceOptions& options) {
  std::vector<NamedToken> tokens = options.named_tokens;
  if (!options.token.empty()) tokens.insert(tokens.begin(), NamedToken{"default", options.token});
  return AccessTokens(std::move(tokens));
}

void RequireEnvId(const std::string& env_id, const char* rpc) {
  if (env_id.empty()) {
    throw BadRequestError(std::string(rpc) + ": env_id is empty; pass the env_id that CreateEnv returned");
  }
}

// The one table of status names is the client's; its codes are gRPC's numbers.
static_assert(static_cast<int>(client::RpcCode::kUnauthenticated) == grpc::StatusCode::UNAUTHENTICATED);
const char* CodeName(grpc::StatusCode code) { return client::RpcCodeName(static_cast<client::RpcCode>(code)); }

// Whether the client of a unary call has stopped waiting for its answer.
bool ClientGaveUp(const grpc::ServerContext& context) {
  return context.IsCancelled() || context.deadline() <= std::chrono::system_clock::now();
}

UnknownEnvError ClosedError(const EnvInstance& instance) {
  return UnknownEnvError("env_id '" + instance.env_id + "' was closed");
}

// On the instance's worker, before a Reset or Step: the instance, cleared of earlier stops;
// UnknownEnvError once it is being closed, ShuttingDownError once every instance was stopped.
HostedInstance& BeginCall(EnvInstance& instance, const std::atomic<bool>& all_stopped) {
  std::lock_guard lock(instance.stop_mutex);
  if (!instance.environment || instance.closing) throw ClosedError(instance);
  if (all_stopped.load())
    throw ShuttingDownError("the server is shutting down and takes no new work; use another server");
  instance.environment->ClearStop();
  return *instance.environment;
}

void StopInstance(EnvInstance& instance, const std::string& cause, bool closing) {
  std::lock_guard lock(instance.stop_mutex);
  if (closing) instance.closing = true;
  if (instance.environment) instance.environment->Stop(cause);
}

}  // namespace

EnvironmentService::EnvironmentService(const EnvServiceOptions& options, std::shared_ptr<InstanceFactory> factory)
    : options_(options),
      factory_(std::move(factory)),
      tokens_(MakeTokens(options)),
      pool_(ResolveThreads(options.threads)),
      registry_(options.max_envs, pool_.num_workers(), options.now),
      log_limiter_(10, std::chrono::seconds(10)) {
  assert(factory_);
  CheckDefaultEnvName(options_.default_env_name, *factory_);
  if (options.max_streams < 1) {
    throw std::invalid_argument("max_streams must be >= 1; got " + std::to_string(options.max_streams));
  }
}

EnvironmentService::~EnvironmentService() { CloseAll("service destroyed"); }

std::string EnvironmentService::Authenticate(const grpc::ServerContextBase& context) const {
  if (tokens_.empty()) return "";
  const auto& metadata = context.client_metadata();
  auto found = metadata.find("authorization");
  if (found == metadata.end()) {
    throw UnauthenticatedError(
        "missing 'authorization' metadata: this server requires 'authorization: Bearer <token>'");
  }
  const std::string_view value(found->second.data(), found->second.size());
  if (auto name = tokens_.Match(value)) return *name;
  throw UnauthenticatedError("wrong 'authorization' metadata (" + std::to_string(value.size()) +
                             " bytes): expected 'Bearer <token>' with one of the server's tokens");
}

grpc::Status EnvironmentService::Failed(const char* rpc, const std::string& peer, const grpc::Status& status) {
  std::string message = status.error_message();
  if (message.size() > kMaxStatusMessageChars) message = sim::ExcerptForMessage(message, kMaxStatusMessageChars);
  const char* code = CodeName(status.error_code());
  const LogRateLimiter::Decision decision = log_limiter_.Check(std::string(rpc) + " " + code);
  if (decision.log) {
    const std::string held_back =
        decision.suppressed_before == 0
            ? std::string()
            : fmt::format(" ({} similar {} {} failures not logged)", decision.suppressed_before, rpc, code);
    const auto level = status.error_code() == grpc::StatusCode::INTERNAL ? spdlog::level::err : spdlog::level::warn;
    spdlog::log(level, "{} from {}: {}: {}{}", rpc, sim::ExcerptForMessage(peer), code,
                sim::ExcerptForMessage(message, 300), held_back);
  }
  return {status.error_code(), message};
}

template <typename Body>
grpc::Status EnvironmentService::Handle(const char* rpc, grpc::ServerContext* context, Body&& body) {
  grpc::Status status;
  try {
    const std::string caller = Authenticate(*context);
    body(caller);
    return grpc::Status::OK;
  } catch (...) {
    status = StatusFromCurrentException();
  }
  return Failed(rpc, context->peer(), status);
}

grpc::Status EnvironmentService::GetServerInfo(grpc::ServerContext* context, const v1::GetServerInfoRequest*,
                                               v1::GetServerInfoResponse* response) {
  return Handle("GetServerInfo", context, [&](const std::string&) {
    response->set_server_version(ServerVersion());
    response->set_protocol_version(kProtocolVersion);
    for (const std::string& name : factory_->EnvNames()) response->add_env_names(name);
    response->set_default_env_name(options_.default_env_name);
    response->set_max_envs(static_cast<std::uint32_t>(registry_.max_envs()));
    response->set_envs_in_use(static_cast<std::uint32_t>(registry_.size()));
  });
}

grpc::Status EnvironmentService::CreateEnv(grpc::ServerContext* context, const v1::CreateEnvRequest* request,
                                           v1::CreateEnvResponse* response) {
  return Handle("CreateEnv", context, [&](const std::string& caller) {
    WorkGuard work(*this);
    DoCreate(*context, caller, *request, response);
  });
}

grpc::Status EnvironmentService::Reset(grpc::ServerContext* context, const v1::ResetRequest* request,
                                       v1::ResetResponse* response) {
  return Handle("Reset", context, [&](const std::string& caller) {
    WorkGuard work(*this);
    DoReset(*context, caller, *request, response);
  });
}

grpc::Status EnvironmentService::Step(grpc::ServerContext* context, const v1::StepRequest* request,
                                      v1::StepResponse* response) {
  return Handle("Step", context, [&](const std::string& caller) {
    WorkGuard work(*this);
    DoStep(*context, caller, *request, response);
  });
}

grpc::Status EnvironmentService::CloseEnv(grpc::ServerContext* context, const v1::CloseEnvRequest* request,
                                          v1::CloseEnvResponse*) {
  return Handle("CloseEnv", context, [&](const std::string& caller) {
    WorkGuard work(*this);
    DoClose(caller, *request);
  });
}

grpc::Status EnvironmentService::GetScene(grpc::ServerContext* context, const v1::GetSceneRequest* request,
                                          v1::GetSceneResponse* response) {
  return Handle("GetScene", context, [&](const std::string& caller) {
    WorkGuard work(*this);
    RequireEnvId(request->env_id(), "GetScene");
    const auto lease = registry_.Acquire(request->env_id(), caller);
    EnvInstance& instance = **lease;
    pool_
        .Submit(instance.worker_index,
                [&instance, response] {
                  if (!instance.environment) throw ClosedError(instance);
                  const std::optional<sim::SceneSnapshot> scene = instance.environment->Scene();
                  if (!scene) {
                    throw sim::EpisodeStateError("GetScene: instance '" + instance.env_id +
                                                 "' has not been Reset yet, so it has no scene");
                  }
                  wire::SceneToProto(*scene, response);
                  response->set_camera_view_png(instance.environment->CameraViewPng());
                })
        .get();
  });
}

grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* EnvironmentService::StepStream(
    grpc::CallbackServerContext* context) {
  return new StepStreamReactor(*this, context);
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

void EnvironmentService::AbandonRunningWork() { abandon_.store(true); }

int EnvironmentService::work_running() const {
  std::lock_guard lock(work_mutex_);
  return work_running_;
}

void EnvironmentService::OpenStream() {
  int open = streams_open_.load();
  do {
    if (open >= options_.max_streams) {
      throw CapacityError("StepStream refused: " + std::to_string(open) + " of --max-streams " +
                          std::to_string(options_.max_streams) +
                          " streams are open; close one, use unary Step, or use another server");
    }
  } while (!streams_open_.compare_exchange_weak(open, open + 1));
}

void EnvironmentService::CloseStream() { streams_open_.fetch_sub(1); }

void EnvironmentService::DoCreate(const grpc::ServerContext& context, const std::string& caller,
                                  const v1::CreateEnvRequest& request, v1::CreateEnvResponse* response) {
  factory_->Check(request, options_.default_env_name);
  const int worker_index = registry_.Reserve();
  auto instance = std::make_shared<EnvInstance>();
  instance->worker_index = worker_index;
  instance->owner = caller;
  // Everything that can fail happens before the instance is registered, so a refused or
  // abandoned create never holds capacity.
  v1::CreateEnvResponse built;
  std::string description;
  try {
    pool_
        .Submit(worker_index,
                [&] {
                  // Queued behind other work: a client that gave up meanwhile gets nothing built.
                  if (ClientGaveUp(context))
                    throw ClientGoneError("CreateEnv: the client gave up before the instance was built");
                  BuiltInstance made = factory_->Create(InstanceRequest{request, options_.default_env_name, &abandon_});
                  assert(made.instance);
                  instance->environment = std::move(made.instance);
                  instance->spec = instance->environment->spec();
                  instance->env_name = made.env_name;
                  built.mutable_config()->Swap(&made.config);
                  description = made.description;
                })
        .get();
    wire::SpecToProto(instance->spec, built.mutable_spec());
    built.mutable_config()->set_env_name(instance->env_name);
    if (ClientGaveUp(context)) throw ClientGoneError("CreateEnv: the client gave up while the instance was built");
  } catch (...) {
    registry_.CancelReservation(worker_index);
    if (instance->environment) DestroyOnWorker(instance);
    throw;
  }
  registry_.Insert(instance);
  built.set_env_id(instance->env_id);
  response->Swap(&built);
  spdlog::info("created {} ({}, {}, {} actions) for {} on worker {}; {} of {} instances in use", instance->env_id,
               instance->env_name, description, instance->spec.num_actions,
               caller.empty() ? "anyone" : "token '" + caller + "'", worker_index, registry_.size(),
               registry_.max_envs());
}

void EnvironmentService::DoReset(const grpc::ServerContext& context, const std::string& caller,
                                 const v1::ResetRequest& request, v1::ResetResponse* response) {
  RequireEnvId(request.env_id(), "Reset");
  const auto lease = registry_.Acquire(request.env_id(), caller);
  EnvInstance& instance = **lease;
  const std::optional<std::uint64_t> seed =
      request.has_seed() ? std::optional<std::uint64_t>(request.seed()) : std::nullopt;
  RunWatchingClient(context, "Reset", instance, [this, &instance, seed, response] {
    const sim::Observation& observation = BeginCall(instance, all_stopped_).Reset(seed);
    wire::ObservationToProto(observation, response->mutable_observation());
    wire::StepInfoToProto(sim::StepInfo{}, response->mutable_info());
  });
}

namespace {

void CheckAction(const EnvInstance& instance, std::int64_t action) {
  if (action < 0 || action >= instance.spec.num_actions) {
    throw sim::InvalidActionError("action " + std::to_string(action) + " is outside [0, " +
                                  std::to_string(instance.spec.num_actions) + ") for env_id '" + instance.env_id + "'");
  }
}

// On the instance's worker.
void RunStep(EnvInstance& instance, const std::atomic<bool>& all_stopped, std::int64_t action,
             v1::StepResponse* response) {
  HostedInstance& hosted = BeginCall(instance, all_stopped);
  const auto start = std::chrono::steady_clock::now();
  const sim::StepResult& result = hosted.Step(static_cast<int>(action));
  response->set_server_step_ms(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  wire::StepResultToProto(result, response);
}

}  // namespace

void EnvironmentService::DoStep(const grpc::ServerContext& context, const std::string& caller,
                                const v1::StepRequest& request, v1::StepResponse* response) {
  RequireEnvId(request.env_id(), "Step");
  const auto lease = registry_.Acquire(request.env_id(), caller);
  EnvInstance& instance = **lease;
  CheckAction(instance, request.action());
  RunWatchingClient(context, "Step", instance, [this, &instance, &request, response] {
    RunStep(instance, all_stopped_, request.action(), response);
  });
  steps_total_.fetch_add(1, std::memory_order_relaxed);
}

void EnvironmentService::StepAsync(const v1::StepRequest& request, const std::string& caller,
                                   v1::StepResponse* response, std::function<void(const grpc::Status&)> done) {
  try {
    auto work = std::make_shared<WorkGuard>(*this);  // a draining server refuses with UNAVAILABLE
    RequireEnvId(request.env_id(), "StepStream");
    std::shared_ptr<InstanceRegistry::Lease> lease = registry_.Acquire(request.env_id(), caller);
    CheckAction(**lease, request.action());
    const int worker_index = (*lease)->worker_index;
    const std::int64_t action = request.action();
    pool_.Submit(worker_index, [this, work, lease, action, response, done = std::move(done)]() mutable {
      grpc::Status status;
      try {
        RunStep(**lease, all_stopped_, action, response);
        steps_total_.fetch_add(1, std::memory_order_relaxed);
      } catch (...) {
        status = StatusFromCurrentException();
      }
      lease.reset();
      work.reset();
      done(status);
    });
  } catch (...) {
    done(StatusFromCurrentException());
  }
}

void EnvironmentService::DoClose(const std::string& caller, const v1::CloseEnvRequest& request) {
  RequireEnvId(request.env_id(), "CloseEnv");
  const std::shared_ptr<EnvInstance> instance = registry_.Remove(request.env_id(), caller);
  StopInstance(*instance, "CloseEnv", true);
  DestroyOnWorker(instance);
  spdlog::info("closed {} ({}); {} of {} instances in use", instance->env_id, instance->env_name, registry_.size(),
               registry_.max_envs());
}

void EnvironmentService::DestroyOnWorker(const std::shared_ptr<EnvInstance>& instance) {
  // Queued behind the instance's in-flight work, on the thread that built it.
  pool_
      .Submit(instance->worker_index,
              [instance] {
                std::unique_ptr<HostedInstance> destroyed;
                {
                  std::lock_guard lock(instance->stop_mutex);
                  destroyed = std::move(instance->environment);
                }
              })
      .get();
}

void EnvironmentService::RunWatchingClient(const grpc::ServerContext& context, const char* rpc, EnvInstance& instance,
                                           std::function<void()> work) {
  std::future<void> done = pool_.Submit(instance.worker_index, std::move(work));
  // Often enough that a robot stops well within half a second of its client going away.
  constexpr auto kPollPeriod = std::chrono::milliseconds(20);
  bool stopped = false;
  while (done.wait_for(kPollPeriod) != std::future_status::ready) {
    if (!stopped && ClientGaveUp(context)) {
      StopInstance(instance,
                   std::string("client gone mid-") + rpc + " (" + sim::ExcerptForMessage(context.peer()) + ")", false);
      stopped = true;
    }
  }
  done.get();
}

int EnvironmentService::CloseIdle(std::chrono::steady_clock::duration idle_timeout) {
  const auto removed = registry_.RemoveIdle(idle_timeout);
  for (const auto& instance : removed) {
    StopInstance(*instance, "idle timeout", true);
    DestroyOnWorker(instance);
    spdlog::info("closed {} ({}) after {:.1f} s idle; {} of {} instances in use", instance->env_id, instance->env_name,
                 std::chrono::duration<double>(idle_timeout).count(), registry_.size(), registry_.max_envs());
  }
  return static_cast<int>(removed.size());
}

int EnvironmentService::CloseAll(const std::string& cause) {
  const auto removed = registry_.RemoveAll();
  for (const auto& instance : removed) {
    StopInstance(*instance, cause, true);
    DestroyOnWorker(instance);
    spdlog::info("closed {} ({}): {}", instance->env_id, instance->env_name, cause);
  }
  return static_cast<int>(removed.size());
}

void EnvironmentService::StopAll(const std::string& cause) {
  all_stopped_.store(true);
  for (const auto& instance : registry_.All()) StopInstance(*instance, cause, false);
}

void EnvironmentService::StopForCaller(const std::string& env_id, const std::string& caller, const std::string& cause) {
  if (auto instance = registry_.Find(env_id, caller)) StopInstance(*instance, cause, false);
}

}  // namespace sam::service
