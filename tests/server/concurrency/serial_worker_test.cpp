#include "server/concurrency/serial_worker.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

namespace sam::concurrency {
namespace {

TEST(SerialWorker, RunsTasksInOrderOnOneThread) {
  SerialWorker worker;
  std::vector<int> order;
  std::vector<std::thread::id> threads(50);
  std::vector<std::future<void>> done;
  for (int k = 0; k < 50; ++k) {
    done.push_back(worker.Submit([&, k] {
      order.push_back(k);
      threads[k] = std::this_thread::get_id();
    }));
  }
  for (auto& f : done) f.get();
  for (int k = 0; k < 50; ++k) EXPECT_EQ(order[k], k);
  for (const auto& id : threads) EXPECT_EQ(id, threads[0]);
  EXPECT_NE(threads[0], std::this_thread::get_id());
  EXPECT_EQ(worker.Submit([] { return 42; }).get(), 42);
}

TEST(SerialWorker, ExceptionsReachTheCallerAndTheWorkerGoesOn) {
  SerialWorker worker;
  auto failing = worker.Submit([]() -> int { throw std::runtime_error("task failed"); });
  EXPECT_THROW(failing.get(), std::runtime_error);
  EXPECT_EQ(worker.Submit([] { return 7; }).get(), 7);
}

TEST(SerialWorker, DestructionFinishesQueuedTasks) {
  std::atomic<int> finished{0};
  {
    SerialWorker worker;
    for (int k = 0; k < 20; ++k) {
      worker.Submit([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        ++finished;
      });
    }
  }
  EXPECT_EQ(finished.load(), 20);
}

}  // namespace
}  // namespace sam::concurrency
