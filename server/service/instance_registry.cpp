#include "server/service/instance_registry.h"

#include <algorithm>
#include <cstdio>
#include <random>

#include "server/service/service_errors.h"
#include "server/sim/text_values.h"

namespace sam::service {

namespace {

// 128 bits from the operating system's generator (std::random_device reads getrandom or
// /dev/urandom here), so knowing other ids, or when they were made, does not help guess one.
std::string RandomEnvId() {
  static std::mutex device_mutex;
  static std::random_device device;
  std::string id = "env-";
  std::lock_guard lock(device_mutex);
  for (int word = 0; word < 4; ++word) {
    char text[9];
    std::snprintf(text, sizeof(text), "%08x", static_cast<unsigned>(device()));
    id += text;
  }
  return id;
}

}  // namespace

InstanceRegistry::InstanceRegistry(int max_envs, int num_workers, SteadyNow now)
    : max_envs_(max_envs), now_(std::move(now)) {
  if (max_envs < 1) throw std::invalid_argument("max_envs must be >= 1; got " + std::to_string(max_envs));
  if (num_workers < 1) {
    throw std::invalid_argument("num_workers must be >= 1; got " + std::to_string(num_workers));
  }
  instances_per_worker_.assign(static_cast<std::size_t>(num_workers), 0);
}

int InstanceRegistry::size() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(entries_.size()) + reserved_;
}

int InstanceRegistry::Reserve() {
  std::lock_guard lock(mutex_);
  const int in_use = static_cast<int>(entries_.size()) + reserved_;
  if (in_use >= max_envs_) {
    throw CapacityError("server is at capacity: " + std::to_string(in_use) + " of --max-envs " +
                        std::to_string(max_envs_) + " instances in use; close one (CloseEnv) or use another server");
  }
  ++reserved_;
  auto least_loaded = std::min_element(instances_per_worker_.begin(), instances_per_worker_.end());
  ++*least_loaded;
  return static_cast<int>(least_loaded - instances_per_worker_.begin());
}

void InstanceRegistry::ReleaseWorker(int worker_index) {
  --instances_per_worker_[static_cast<std::size_t>(worker_index)];
}

void InstanceRegistry::CancelReservation(int worker_index) {
  std::lock_guard lock(mutex_);
  --reserved_;
  ReleaseWorker(worker_index);
}

void InstanceRegistry::Insert(const std::shared_ptr<EnvInstance>& instance) {
  std::lock_guard lock(mutex_);
  --reserved_;
  do {
    instance->env_id = RandomEnvId();
  } while (entries_.count(instance->env_id) != 0);
  entries_[instance->env_id] = Entry{instance, now_(), 0};
}

InstanceRegistry::Lease::Lease(InstanceRegistry& registry, std::shared_ptr<EnvInstance> instance)
    : registry_(registry), instance_(std::move(instance)) {}

InstanceRegistry::Lease::~Lease() {
  std::lock_guard lock(registry_.mutex_);
  auto found = registry_.entries_.find(instance_->env_id);
  if (found != registry_.entries_.end() && found->second.instance == instance_) {
    --found->second.calls_in_flight;
    found->second.last_used = registry_.now_();
  }
}

std::map<std::string, InstanceRegistry::Entry>::iterator InstanceRegistry::FindOwned(const std::string& env_id,
                                                                                     const std::string& caller,
                                                                                     const char* doing) {
  auto found = entries_.find(env_id);
  if (found == entries_.end()) {
    throw UnknownEnvError("unknown env_id '" + sim::ExcerptForMessage(env_id) + "': " + doing +
                          " an instance never created on this server, closed, or closed after being idle");
  }
  if (found->second.instance->owner != caller) {
    throw PermissionError("env_id '" + env_id +
                          "' was created with another token; only the token that created an "
                          "instance may use or close it (this call's token: '" +
                          caller + "')");
  }
  return found;
}

std::unique_ptr<InstanceRegistry::Lease> InstanceRegistry::Acquire(const std::string& env_id,
                                                                   const std::string& caller) {
  std::lock_guard lock(mutex_);
  auto found = FindOwned(env_id, caller, "cannot use");
  ++found->second.calls_in_flight;
  found->second.last_used = now_();
  return std::make_unique<Lease>(*this, found->second.instance);
}

std::shared_ptr<EnvInstance> InstanceRegistry::Remove(const std::string& env_id, const std::string& caller) {
  std::lock_guard lock(mutex_);
  auto found = FindOwned(env_id, caller, "nothing to close:");
  std::shared_ptr<EnvInstance> instance = found->second.instance;
  ReleaseWorker(instance->worker_index);
  entries_.erase(found);
  return instance;
}

std::vector<std::shared_ptr<EnvInstance>> InstanceRegistry::RemoveIdle(Clock::duration idle_timeout) {
  std::lock_guard lock(mutex_);
  const Clock::time_point now = now_();
  std::vector<std::shared_ptr<EnvInstance>> removed;
  for (auto it = entries_.begin(); it != entries_.end();) {
    if (it->second.calls_in_flight == 0 && now - it->second.last_used >= idle_timeout) {
      ReleaseWorker(it->second.instance->worker_index);
      removed.push_back(it->second.instance);
      it = entries_.erase(it);
    } else {
      ++it;
    }
  }
  return removed;
}

std::vector<std::shared_ptr<EnvInstance>> InstanceRegistry::RemoveAll() {
  std::lock_guard lock(mutex_);
  std::vector<std::shared_ptr<EnvInstance>> removed;
  for (auto& [id, entry] : entries_) {
    ReleaseWorker(entry.instance->worker_index);
    removed.push_back(entry.instance);
  }
  entries_.clear();
  return removed;
}

std::shared_ptr<EnvInstance> InstanceRegistry::Find(const std::string& env_id, const std::string& caller) const {
  std::lock_guard lock(mutex_);
  auto found = entries_.find(env_id);
  if (found == entries_.end() || found->second.instance->owner != caller) return nullptr;
  return found->second.instance;
}

std::vector<std::shared_ptr<EnvInstance>> InstanceRegistry::All() const {
  std::lock_guard lock(mutex_);
  std::vector<std::shared_ptr<EnvInstance>> all;
  for (const auto& [id, entry] : entries_) all.push_back(entry.instance);
  return all;
}

}  // namespace sam::service
