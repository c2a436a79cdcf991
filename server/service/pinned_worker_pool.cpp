#include "server/service/pinned_worker_pool.h"

#include <stdexcept>
#include <string>

namespace sam::service {

PinnedWorkerPool::PinnedWorkerPool(int num_workers) {
  if (num_workers < 1) {
    throw std::invalid_argument("worker pool needs at least 1 thread; got " + std::to_string(num_workers));
  }
  for (int i = 0; i < num_workers; ++i) workers_.push_back(std::make_unique<Worker>());
  for (auto& worker : workers_) {
    Worker* raw = worker.get();
    worker->thread = std::thread([raw] { Run(*raw); });
  }
}

PinnedWorkerPool::~PinnedWorkerPool() {
  for (auto& worker : workers_) {
    std::lock_guard lock(worker->mutex);
    worker->stopping = true;
    worker->wake.notify_all();
  }
  for (auto& worker : workers_) worker->thread.join();
}

void PinnedWorkerPool::Enqueue(int worker_index, std::function<void()> task) {
  if (worker_index < 0 || worker_index >= num_workers()) {
    throw std::out_of_range("worker index " + std::to_string(worker_index) + " is outside [0, " +
                            std::to_string(num_workers()) + ")");
  }
  Worker& worker = *workers_[static_cast<std::size_t>(worker_index)];
  std::lock_guard lock(worker.mutex);
  worker.queue.push_back(std::move(task));
  worker.wake.notify_one();
}

void PinnedWorkerPool::Run(Worker& worker) {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock lock(worker.mutex);
      worker.wake.wait(lock, [&] { return worker.stopping || !worker.queue.empty(); });
      if (worker.queue.empty()) return;  // stopping and drained
      task = std::move(worker.queue.front());
      worker.queue.pop_front();
    }
    task();  // packaged_task: exceptions go to the future
  }
}

}  // namespace sam::service
