// Capacity, lookup, worker balance and idle selection of the instance registry.
#include <gtest/gtest.h>

#include <chrono>

#include "server/service/instance_registry.h"
#include "server/service/service_errors.h"

namespace sam::service {
namespace {

std::shared_ptr<EnvInstance> Add(InstanceRegistry& registry) {
  auto instance = std::make_shared<EnvInstance>();
  instance->worker_index = registry.Reserve();
  registry.Insert(instance);
  return instance;
}

TEST(InstanceRegistry, CapacityCountsReservationsAndFreesOnRemove) {
  InstanceRegistry registry(2, 2);
  auto a = Add(registry);
  const int reserved_worker = registry.Reserve();
  EXPECT_THROW(registry.Reserve(), CapacityError);
  registry.CancelReservation(reserved_worker);
  auto b = Add(registry);
  EXPECT_NE(a->env_id, b->env_id);
  EXPECT_NE(a->worker_index, b->worker_index);  // spread over the workers
  EXPECT_THROW(registry.Reserve(), CapacityError);
  registry.Remove(a->env_id);
  EXPECT_EQ(registry.size(), 1);
  EXPECT_NO_THROW(Add(registry));
}

TEST(InstanceRegistry, UnknownIdsThrowNamingTheId) {
  InstanceRegistry registry(4, 1);
  try {
    registry.Acquire("env-ghost");
    FAIL();
  } catch (const UnknownEnvError& error) {
    EXPECT_NE(std::string(error.what()).find("env-ghost"), std::string::npos);
  }
  EXPECT_THROW(registry.Remove("env-ghost"), UnknownEnvError);
}

TEST(InstanceRegistry, IdleRemovalSkipsLeasedAndRecentlyUsedInstances) {
  SteadyClock::time_point now{};  // the registry's time, moved by the test
  InstanceRegistry registry(4, 1, [&now] { return now; });
  auto leased = Add(registry);
  auto idle = Add(registry);
  auto lease = registry.Acquire(leased->env_id);
  now += std::chrono::milliseconds(19);
  EXPECT_TRUE(registry.RemoveIdle(std::chrono::milliseconds(20)).empty()) << "idle for 19 ms of 20";
  now += std::chrono::milliseconds(1);
  auto removed = registry.RemoveIdle(std::chrono::milliseconds(20));
  ASSERT_EQ(removed.size(), 1u);
  EXPECT_EQ(removed[0], idle);
  now += std::chrono::hours(1);
  lease.reset();  // just used: not idle yet, however long the call took
  EXPECT_TRUE(registry.RemoveIdle(std::chrono::milliseconds(20)).empty());
  now += std::chrono::milliseconds(20);
  EXPECT_EQ(registry.RemoveIdle(std::chrono::milliseconds(20)).size(), 1u);
  EXPECT_EQ(registry.size(), 0);
}

}  // namespace
}  // namespace sam::service
