// The sam.v1.Environment service: hosts isolated instances made by an InstanceFactory
// (hosted_instance.h: simulations, tracked robots), each pinned to one worker of a pool, and
// maps every error to a status code (status_from_exception.h).
// The unary handlers are plain methods, so tests and the fuzz driver can call them directly;
// StepStream is a callback-API reactor (step_stream_reactor.h), so an open stream that sends
// nothing holds no thread.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sam/v1/environment.grpc.pb.h"
#include "server/concurrency/steady_now.h"
#include "server/service/access_tokens.h"
#include "server/service/hosted_instance.h"
#include "server/service/instance_registry.h"
#include "server/service/log_rate_limiter.h"
#include "server/service/pinned_worker_pool.h"

namespace sam::service {

inline constexpr std::uint32_t kProtocolVersion = 1;
const char* ServerVersion();

// A status message quotes at most this much; longer ones are cut (and say so).
inline constexpr std::size_t kMaxStatusMessageChars = 1024;

struct EnvServiceOptions {
  std::string default_env_name = "SmallEmpty";  // what an empty config means: one of the factory's EnvNames
  int max_envs = 64;
  int threads = 0;  // worker threads; 0 = one per core
  // Access: with `token` and/or `named_tokens`, calls need "authorization: Bearer <token>" and
  // an instance can be used only with the token that created it. `token` is named "default".
  std::string token;
  std::vector<NamedToken> named_tokens;
  int max_streams = 256;  // StepStreams open at once; one more gets RESOURCE_EXHAUSTED
  // The time the idle timeout and the throughput log go by: the steady clock, or a test's own.
  SteadyNow now = SteadyClock::now;
};

class EnvironmentService final : public v1::Environment::WithRawCallbackMethod_StepStream<v1::Environment::Service> {
 public:
  // Throws sim::ConfigError for a default env name the factory does not serve,
  // std::invalid_argument for a bad capacity, thread count, stream limit or token set.
  EnvironmentService(const EnvServiceOptions& options, std::shared_ptr<InstanceFactory> factory);
  ~EnvironmentService() override;  // closes every instance

  grpc::Status GetServerInfo(grpc::ServerContext* context, const v1::GetServerInfoRequest* request,
                             v1::GetServerInfoResponse* response) override;
  grpc::Status CreateEnv(grpc::ServerContext* context, const v1::CreateEnvRequest* request,
                         v1::CreateEnvResponse* response) override;
  grpc::Status Reset(grpc::ServerContext* context, const v1::ResetRequest* request,
                     v1::ResetResponse* response) override;
  grpc::Status Step(grpc::ServerContext* context, const v1::StepRequest* request, v1::StepResponse* response) override;
  grpc::Status CloseEnv(grpc::ServerContext* context, const v1::CloseEnvRequest* request,
                        v1::CloseEnvResponse* response) override;
  grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* StepStream(
      grpc::CallbackServerContext* context) override;
  grpc::Status GetScene(grpc::ServerContext* context, const v1::GetSceneRequest* request,
                        v1::GetSceneResponse* response) override;

  // Closes the instances unused for at least `idle_timeout` (stopping each, cause "idle
  // timeout"); returns how many.
  int CloseIdle(std::chrono::steady_clock::duration idle_timeout);
  int CloseAll(const std::string& cause = "shutdown");
  // Stops every instance now (HostedInstance::Stop) and lets no Reset or Step start after it
  // (UNAVAILABLE), closing none: a shutdown's first act. Irreversible.
  void StopAll(const std::string& cause);

  // Shutdown, first half: from now on new work is refused with UNAVAILABLE; waits until the
  // work already running (creating, resetting, stepping, closing) has finished or `grace`
  // has passed. Returns whether everything finished.
  bool DrainWork(std::chrono::milliseconds grace);
  // Makes every running Reset or Step stop at its next physics step (its client gets
  // UNAVAILABLE); for a drain whose grace has passed. Irreversible.
  void AbandonRunningWork();

  int instances_in_use() const { return registry_.size(); }
  int streams_open() const { return streams_open_.load(); }
  int work_running() const;
  std::uint64_t steps_total() const { return steps_total_.load(std::memory_order_relaxed); }
  int num_workers() const { return pool_.num_workers(); }
  const AccessTokens& tokens() const { return tokens_; }

  // --- for the StepStream reactor -------------------------------------------------------------
  // The token name of the call (the owner of what it creates); throws UnauthenticatedError.
  std::string Authenticate(const grpc::ServerContextBase& context) const;
  // Counts one more open stream; throws CapacityError past --max-streams.
  void OpenStream();
  void CloseStream();
  // Checks `request`, then steps its instance on the instance's worker and calls `done` there
  // with the status (the response filled when OK). Never throws: every failure goes to `done`.
  void StepAsync(const v1::StepRequest& request, const std::string& caller, v1::StepResponse* response,
                 std::function<void(const grpc::Status&)> done);
  // Stops the instance `env_id` of `caller` when there is one (a stream's client went away).
  void StopForCaller(const std::string& env_id, const std::string& caller, const std::string& cause);
  // Logs a failed call (rate-limited per RPC and code) and returns `status` with its message
  // bounded to kMaxStatusMessageChars.
  grpc::Status Failed(const char* rpc, const std::string& peer, const grpc::Status& status);

 private:
  template <typename Body>
  grpc::Status Handle(const char* rpc, grpc::ServerContext* context, Body&& body);

  void DoCreate(const grpc::ServerContext& context, const std::string& caller, const v1::CreateEnvRequest& request,
                v1::CreateEnvResponse* response);
  void DoReset(const grpc::ServerContext& context, const std::string& caller, const v1::ResetRequest& request,
               v1::ResetResponse* response);
  void DoStep(const grpc::ServerContext& context, const std::string& caller, const v1::StepRequest& request,
              v1::StepResponse* response);
  void DoClose(const std::string& caller, const v1::CloseEnvRequest& request);
  // Runs `work` on the instance's worker and waits for it; while it runs, a client that gives
  // up stops the instance (cause "client gone mid-<rpc>").
  void RunWatchingClient(const grpc::ServerContext& context, const char* rpc, EnvInstance& instance,
                         std::function<void()> work);
  void DestroyOnWorker(const std::shared_ptr<EnvInstance>& instance);

 public:
  // Counts one piece of running work; refuses it (ShuttingDownError) once draining.
  class WorkGuard {
   public:
    explicit WorkGuard(EnvironmentService& service);
    ~WorkGuard();
    WorkGuard(const WorkGuard&) = delete;
    WorkGuard& operator=(const WorkGuard&) = delete;

   private:
    EnvironmentService& service_;
  };

 private:
  EnvServiceOptions options_;
  std::shared_ptr<InstanceFactory> factory_;
  AccessTokens tokens_;
  PinnedWorkerPool pool_;
  InstanceRegistry registry_;
  std::atomic<std::uint64_t> steps_total_{0};
  std::atomic<int> streams_open_{0};
  std::atomic<bool> abandon_{false};      // read by every environment between physics steps
  std::atomic<bool> all_stopped_{false};  // StopAll ran
  LogRateLimiter log_limiter_;

  mutable std::mutex work_mutex_;
  std::condition_variable work_done_;
  int work_running_ = 0;   // guarded by work_mutex_
  bool draining_ = false;  // guarded by work_mutex_
};

}  // namespace sam::service
