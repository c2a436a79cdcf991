#include "server/service/pinned_worker_pool.h"

#include <stdexcept>
#include <string>

namespace sam::service {

PinnedWorkerPool::PinnedWorkerPool(int num_workers) {
  if (num_workers < 1) {
    throw std::invalid_argument("worker pool needs at least 1 thread; got " + std::to_string(num_workers));
  }
  for (int i = 0; i < num_workers; ++i) workers_.push_back(std::make_unique<concurrency::SerialWorker>());
}

// Each worker finishes its queued tasks before it joins.
PinnedWorkerPool::~PinnedWorkerPool() = default;

concurrency::SerialWorker& PinnedWorkerPool::Worker(int worker_index) {
  if (worker_index < 0 || worker_index >= num_workers()) {
    throw std::out_of_range("worker index " + std::to_string(worker_index) + " is outside [0, " +
                            std::to_string(num_workers()) + ")");
  }
  return *workers_[static_cast<std::size_t>(worker_index)];
}

}  // namespace sam::service
