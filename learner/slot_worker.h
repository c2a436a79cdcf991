// One thread that runs jobs in order: each environment instance lives on its own worker, so an
// instance (and its EGL context) is only ever touched by the thread that created it.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>

namespace sam::learner {

class SlotWorker {
 public:
  SlotWorker();
  ~SlotWorker();  // finishes queued jobs, then joins
  SlotWorker(const SlotWorker&) = delete;
  SlotWorker& operator=(const SlotWorker&) = delete;

  // Runs `job` on the worker thread; the future carries its exception, if any.
  std::future<void> Submit(std::function<void()> job);

 private:
  void Loop();
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::packaged_task<void()>> jobs_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace sam::learner
