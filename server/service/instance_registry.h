// The instances one server hosts: capacity, env_id lookup, which worker each is pinned to,
// and which have been idle too long. Thread-safe. It never touches a sim::Environment: the
// service creates, steps and destroys those on the instance's worker thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "server/concurrency/steady_now.h"
#include "server/service/hosted_instance.h"

namespace sam::service {

struct EnvInstance {
  std::string env_id;  // "env-" and 128 random bits in hex: unguessable
  int worker_index = 0;
  std::string env_name;  // what it was built from (a preset, a station's room)
  std::string owner;     // name of the token that created it ("" on a server without tokens)
  sim::EnvSpec spec;
  // Built, stepped and destroyed only on the worker thread `worker_index`; null once closed.
  // `stop_mutex` guards the pointer against Stop from other threads, and `closing`.
  std::unique_ptr<HostedInstance> environment;
  std::mutex stop_mutex;
  bool closing = false;  // removed from the registry: no Reset or Step may start
};

class InstanceRegistry {
 public:
  using Clock = SteadyClock;

  // `now` tells the idle timeout's time.
  InstanceRegistry(int max_envs, int num_workers, SteadyNow now = SteadyClock::now);

  int max_envs() const { return max_envs_; }
  int size() const;  // hosted plus reserved

  // Reserves capacity for one instance and picks the least-loaded worker for it. Throws
  // CapacityError naming the capacity when the server is full.
  int Reserve();
  void CancelReservation(int worker_index);
  // Turns a reservation into a hosted instance and gives it a fresh, unguessable env_id.
  void Insert(const std::shared_ptr<EnvInstance>& instance);

  // Holds an instance for one call: it is not idle while a lease is alive.
  class Lease {
   public:
    Lease(InstanceRegistry& registry, std::shared_ptr<EnvInstance> instance);
    ~Lease();
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    EnvInstance& operator*() const { return *instance_; }
    EnvInstance* operator->() const { return instance_.get(); }

   private:
    InstanceRegistry& registry_;
    std::shared_ptr<EnvInstance> instance_;
  };
  // Throws UnknownEnvError naming the env_id, PermissionError when `caller` (a token name) is
  // not the instance's owner.
  std::unique_ptr<Lease> Acquire(const std::string& env_id, const std::string& caller = "");

  // Forgets an instance; throws as Acquire. The caller destroys its environment.
  std::shared_ptr<EnvInstance> Remove(const std::string& env_id, const std::string& caller = "");
  // Forgets every instance without a call in flight and unused for at least `idle_timeout`.
  std::vector<std::shared_ptr<EnvInstance>> RemoveIdle(Clock::duration idle_timeout);
  std::vector<std::shared_ptr<EnvInstance>> RemoveAll();
  // The instance `env_id` when `caller` owns it, else null; it stays registered (no lease).
  std::shared_ptr<EnvInstance> Find(const std::string& env_id, const std::string& caller) const;
  std::vector<std::shared_ptr<EnvInstance>> All() const;

 private:
  struct Entry {
    std::shared_ptr<EnvInstance> instance;
    Clock::time_point last_used;
    int calls_in_flight = 0;
  };
  void ReleaseWorker(int worker_index);
  // The entry of `env_id` owned by `caller`; throws UnknownEnvError or PermissionError.
  std::map<std::string, Entry>::iterator FindOwned(const std::string& env_id, const std::string& caller,
                                                   const char* doing);

  const int max_envs_;
  const SteadyNow now_;
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
  std::vector<int> instances_per_worker_;
  int reserved_ = 0;
};

}  // namespace sam::service
