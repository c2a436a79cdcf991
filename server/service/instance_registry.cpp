#include "server/service/instance_registry.h"

#include <algorithm>
#include <cstdio>
#include <random>

#include "server/service/service_errors.h"

namespace sam::service {

namespace {

std::string RandomIdPrefix() {
  std::random_device device;
  const std::uint32_t bits = device();
  char text[16];
  std::snprintf(text, sizeof(text), "%08x", bits);
  return text;
}

}  // namespace

InstanceRegistry::InstanceRegistry(int max_envs, int num_workers)
    : max_envs_(max_envs), id_prefix_(RandomIdPrefix()) {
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
                        std::to_string(max_envs_) +
                        " instances in use; close one (CloseEnv) or use another server");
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
  char serial[24];
  std::snprintf(serial, sizeof(serial), "%06llu", static_cast<unsigned long long>(next_serial_++));
  instance->env_id = "env-" + id_prefix_ + "-" + serial;
  entries_[instance->env_id] = Entry{instance, Clock::now(), 0};
}

InstanceRegistry::Lease::Lease(InstanceRegistry& registry, std::shared_ptr<EnvInstance> instance)
    : registry_(registry), instance_(std::move(instance)) {}

InstanceRegistry::Lease::~Lease() {
  std::lock_guard lock(registry_.mutex_);
  auto found = registry_.entries_.find(instance_->env_id);
  if (found != registry_.entries_.end() && found->second.instance == instance_) {
    --found->second.calls_in_flight;
    found->second.last_used = Clock::now();
  }
}

std::unique_ptr<InstanceRegistry::Lease> InstanceRegistry::Acquire(const std::string& env_id) {
  std::lock_guard lock(mutex_);
  auto found = entries_.find(env_id);
  if (found == entries_.end()) {
    throw UnknownEnvError("unknown env_id '" + env_id +
                          "': never created on this server, closed, or closed after being idle");
  }
  ++found->second.calls_in_flight;
  found->second.last_used = Clock::now();
  return std::make_unique<Lease>(*this, found->second.instance);
}

std::shared_ptr<EnvInstance> InstanceRegistry::Remove(const std::string& env_id) {
  std::lock_guard lock(mutex_);
  auto found = entries_.find(env_id);
  if (found == entries_.end()) {
    throw UnknownEnvError("unknown env_id '" + env_id + "': nothing to close");
  }
  std::shared_ptr<EnvInstance> instance = found->second.instance;
  ReleaseWorker(instance->worker_index);
  entries_.erase(found);
  return instance;
}

std::vector<std::shared_ptr<EnvInstance>> InstanceRegistry::RemoveIdle(Clock::duration idle_timeout) {
  std::lock_guard lock(mutex_);
  const Clock::time_point now = Clock::now();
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

}  // namespace sam::service
