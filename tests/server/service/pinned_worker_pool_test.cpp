// Tasks for one worker run in order on one thread; workers run in parallel; errors reach the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <set>

#include "server/service/pinned_worker_pool.h"

namespace sam::service {
namespace {

TEST(PinnedWorkerPool, OneWorkerRunsItsTasksInOrderOnOneThread) {
  PinnedWorkerPool pool(3);
  std::vector<int> order;
  std::set<std::thread::id> threads;
  std::vector<std::future<void>> done;
  for (int i = 0; i < 50; ++i) {
    done.push_back(pool.Submit(1, [&, i] {
      order.push_back(i);
      threads.insert(std::this_thread::get_id());
    }));
  }
  for (auto& f : done) f.get();
  ASSERT_EQ(order.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(order[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(threads.size(), 1u);
}

TEST(PinnedWorkerPool, WorkersRunInParallel) {
  PinnedWorkerPool pool(2);
  std::atomic<int> arrived{0};
  auto wait_for_both = [&] {
    ++arrived;
    while (arrived < 2) std::this_thread::yield();  // deadlocks unless both run at once
    return true;
  };
  auto a = pool.Submit(0, wait_for_both);
  auto b = pool.Submit(1, wait_for_both);
  EXPECT_TRUE(a.get());
  EXPECT_TRUE(b.get());
}

TEST(PinnedWorkerPool, ExceptionsReachTheCallerAndBadIndicesAreRejected) {
  PinnedWorkerPool pool(1);
  auto failing = pool.Submit(0, []() -> int { throw std::runtime_error("boom"); });
  EXPECT_THROW(failing.get(), std::runtime_error);
  EXPECT_EQ(pool.Submit(0, [] { return 4; }).get(), 4);
  EXPECT_THROW(pool.Submit(1, [] {}), std::out_of_range);
  EXPECT_THROW(PinnedWorkerPool(0), std::invalid_argument);
}

}  // namespace
}  // namespace sam::service
