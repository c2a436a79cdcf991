// A fixed set of worker threads, each with its own FIFO queue. Work for one instance always goes
// to the same worker, so an instance's requests run in order and one at a time (serial_worker.h),
// while distinct instances run in parallel on at most num_workers threads.
#pragma once

#include <future>
#include <memory>
#include <vector>

#include "server/concurrency/serial_worker.h"

namespace sam::service {

class PinnedWorkerPool {
 public:
  explicit PinnedWorkerPool(int num_workers);  // throws std::invalid_argument for < 1
  ~PinnedWorkerPool();                         // finishes every queued task, then joins
  PinnedWorkerPool(const PinnedWorkerPool&) = delete;
  PinnedWorkerPool& operator=(const PinnedWorkerPool&) = delete;

  int num_workers() const { return static_cast<int>(workers_.size()); }

  // Runs `task` on worker `worker_index` after everything queued there before it. Exceptions
  // thrown by the task reach the caller through the future.
  template <typename Task>
  auto Submit(int worker_index, Task task) -> std::future<decltype(task())> {
    return Worker(worker_index).Submit(std::move(task));
  }

 private:
  concurrency::SerialWorker& Worker(int worker_index);

  std::vector<std::unique_ptr<concurrency::SerialWorker>> workers_;
};

}  // namespace sam::service
