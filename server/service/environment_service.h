// The sam.v1.Environment service: hosts isolated simulation instances, each pinned to one
// worker of a pool, and maps every error to a status code (status_from_exception.h).
// The handlers are plain methods, so tests and the fuzz driver can call them directly.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <cstdint>
#include <string>

#include "sam/v1/environment.grpc.pb.h"
#include "server/service/instance_registry.h"
#include "server/service/pinned_worker_pool.h"

namespace sam::service {

inline constexpr std::uint32_t kProtocolVersion = 1;
const char* ServerVersion();

struct EnvServiceOptions {
  std::string default_env_name = "SmallEmpty";  // what an empty config means
  int max_envs = 64;
  int threads = 0;  // worker threads; 0 = one per core
  std::string token;  // when not empty, calls need "authorization: Bearer <token>"
};

class EnvironmentService final : public v1::Environment::Service {
 public:
  // Throws sim::ConfigError for an unknown default env name, std::invalid_argument for a bad
  // capacity or thread count.
  explicit EnvironmentService(const EnvServiceOptions& options);
  ~EnvironmentService() override;  // closes every instance

  grpc::Status GetServerInfo(grpc::ServerContext* context, const v1::GetServerInfoRequest* request,
                             v1::GetServerInfoResponse* response) override;
  grpc::Status CreateEnv(grpc::ServerContext* context, const v1::CreateEnvRequest* request,
                         v1::CreateEnvResponse* response) override;
  grpc::Status Reset(grpc::ServerContext* context, const v1::ResetRequest* request,
                     v1::ResetResponse* response) override;
  grpc::Status Step(grpc::ServerContext* context, const v1::StepRequest* request,
                    v1::StepResponse* response) override;
  grpc::Status CloseEnv(grpc::ServerContext* context, const v1::CloseEnvRequest* request,
                        v1::CloseEnvResponse* response) override;
  grpc::Status StepStream(grpc::ServerContext* context,
                          grpc::ServerReaderWriter<v1::StepResponse, v1::StepRequest>* stream) override;

  // Closes the instances unused for at least `idle_timeout`; returns how many.
  int CloseIdle(std::chrono::steady_clock::duration idle_timeout);
  int CloseAll();

  // Shutdown, first half: from now on new work is refused with UNAVAILABLE; waits until the
  // work already running (creating, resetting, stepping, closing) has finished or `grace`
  // has passed. Returns whether everything finished.
  bool DrainWork(std::chrono::milliseconds grace);

  int instances_in_use() const { return registry_.size(); }
  std::uint64_t steps_total() const { return steps_total_.load(std::memory_order_relaxed); }
  int num_workers() const { return pool_.num_workers(); }

 private:
  grpc::Status CheckToken(const grpc::ServerContext* context) const;
  template <typename Body>
  grpc::Status Handle(const char* rpc, const grpc::ServerContext* context, Body&& body);

  void DoCreate(const v1::CreateEnvRequest& request, v1::CreateEnvResponse* response);
  void DoReset(const v1::ResetRequest& request, v1::ResetResponse* response);
  void DoStep(const v1::StepRequest& request, v1::StepResponse* response);
  void DoClose(const v1::CloseEnvRequest& request);
  void DestroyOnWorker(const std::shared_ptr<EnvInstance>& instance);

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

  EnvServiceOptions options_;
  PinnedWorkerPool pool_;
  InstanceRegistry registry_;
  std::atomic<std::uint64_t> steps_total_{0};

  std::mutex work_mutex_;
  std::condition_variable work_done_;
  int work_running_ = 0;  // guarded by work_mutex_
  bool draining_ = false;  // guarded by work_mutex_
};

}  // namespace sam::service
