// One thread that runs submitted tasks in order. Everything that belongs to one instance runs on
// its worker, so the instance's calls run in order and one at a time without a lock of their
// own; distinct workers run in parallel. (An environment is tied to no thread:
// environment_interface.h; the worker is for the order, not for the EGL context.)
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <thread>

namespace sam::concurrency {

class SerialWorker {
 public:
  SerialWorker();
  ~SerialWorker();  // finishes every queued task, then joins
  SerialWorker(const SerialWorker&) = delete;
  SerialWorker& operator=(const SerialWorker&) = delete;

  // Runs `task` after everything submitted before it; its result or exception reaches the caller
  // through the future.
  template <typename Task>
  auto Submit(Task task) -> std::future<decltype(task())> {
    using Result = decltype(task());
    auto packaged = std::make_shared<std::packaged_task<Result()>>(std::move(task));
    std::future<Result> result = packaged->get_future();
    Enqueue([packaged] { (*packaged)(); });
    return result;
  }

 private:
  void Enqueue(std::function<void()> task);
  void Loop();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> queue_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace sam::concurrency
