// 16 concurrent clients, each with its own instance, 100 steps each; every client's episode
// matches what the same seed and actions give alone.
#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "tests/server/test_server.h"

namespace sam::testing {
namespace {

struct Trace {
  std::vector<double> rewards;
  std::vector<float> last_observation;
  std::string error;
};

Trace RunClient(const std::shared_ptr<client::EnvClient>& client, int index, int steps) {
  Trace trace;
  try {
    client::RemoteEnvironment env(client, {"SmallEmpty", {}, static_cast<std::uint64_t>(index)});
    env.Reset(static_cast<std::uint64_t>(100 + index));
    std::mt19937 generator(static_cast<unsigned>(index));
    std::uniform_int_distribution<int> pick(0, env.spec().num_actions - 1);
    std::uint64_t episode = 0;
    for (int i = 0; i < steps; ++i) {
      const sim::StepResult result = env.Step(pick(generator));
      trace.rewards.push_back(result.info.reward);
      if (result.info.done) env.Reset(1000 + 16 * ++episode + static_cast<std::uint64_t>(index));
    }
    trace.last_observation = env.observation().data;
  } catch (const std::exception& error) {
    trace.error = error.what();
  }
  return trace;
}

TEST(EnvServerConcurrency, SixteenClientsStepTheirOwnInstancesInParallel) {
  constexpr int kClients = 16;
  constexpr int kSteps = 100;
  auto server = StartServer();
  std::vector<Trace> traces(kClients);
  std::vector<std::thread> threads;
  for (int i = 0; i < kClients; ++i) {
    threads.emplace_back([&, i] { traces[static_cast<std::size_t>(i)] = RunClient(ClientFor(*server), i, kSteps); });
  }
  for (auto& thread : threads) thread.join();
  for (int i = 0; i < kClients; ++i) {
    ASSERT_EQ(traces[static_cast<std::size_t>(i)].error, "") << "client " << i;
    ASSERT_EQ(traces[static_cast<std::size_t>(i)].rewards.size(), static_cast<std::size_t>(kSteps));
  }
  EXPECT_EQ(server->service().steps_total(), static_cast<std::uint64_t>(kClients * kSteps));
  EXPECT_EQ(server->service().instances_in_use(), 0);

  // Isolation: two clients replayed alone give the same episodes as under contention.
  for (int i : {0, 7}) {
    const Trace alone = RunClient(ClientFor(*server), i, kSteps);
    EXPECT_EQ(alone.rewards, traces[static_cast<std::size_t>(i)].rewards) << "client " << i;
    EXPECT_EQ(alone.last_observation, traces[static_cast<std::size_t>(i)].last_observation) << "client " << i;
  }
}

}  // namespace
}  // namespace sam::testing
