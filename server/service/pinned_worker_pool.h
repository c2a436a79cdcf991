// A fixed set of worker threads, each with its own FIFO queue. Work for one simulation instance
// always goes to the same worker, so an instance's requests run in order on one thread (its
// EGL context and Bullet world never change threads), while distinct instances run in parallel.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace sam::service {

class PinnedWorkerPool {
 public:
  explicit PinnedWorkerPool(int num_workers);  // throws std::invalid_argument for < 1
  ~PinnedWorkerPool();                          // finishes every queued task, then joins
  PinnedWorkerPool(const PinnedWorkerPool&) = delete;
  PinnedWorkerPool& operator=(const PinnedWorkerPool&) = delete;

  int num_workers() const { return static_cast<int>(workers_.size()); }

  // Runs `task` on worker `worker_index` after everything queued there before it. Exceptions
  // thrown by the task reach the caller through the future.
  template <typename Task>
  auto Submit(int worker_index, Task task) -> std::future<decltype(task())> {
    using Result = decltype(task());
    auto packaged = std::make_shared<std::packaged_task<Result()>>(std::move(task));
    std::future<Result> result = packaged->get_future();
    Enqueue(worker_index, [packaged] { (*packaged)(); });
    return result;
  }

 private:
  struct Worker {
    std::mutex mutex;
    std::condition_variable wake;
    std::deque<std::function<void()>> queue;
    bool stopping = false;
    std::thread thread;
  };
  void Enqueue(int worker_index, std::function<void()> task);
  static void Run(Worker& worker);

  std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace sam::service
