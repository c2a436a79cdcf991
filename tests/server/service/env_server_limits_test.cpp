// Capacity (RESOURCE_EXHAUSTED) and the idle timeout.
#include <gtest/gtest.h>

#include "tests/server/test_server.h"
#include "tests/server/test_time.h"

namespace sam::testing {
namespace {

using client::RpcCode;

TEST(EnvServerLimits, CapacityReachedIsResourceExhaustedUntilAnInstanceCloses) {
  auto options = TestServerOptions();
  options.service.max_envs = 2;
  auto server = StartServer(options);
  auto client = ClientFor(*server);
  const auto a = client->CreateEnv({});
  const auto b = client->CreateEnv({});
  try {
    client->CreateEnv({});
    FAIL() << "a third instance was created on a server with --max-envs 2";
  } catch (const client::EnvClientError& error) {
    EXPECT_EQ(error.code(), RpcCode::kResourceExhausted);
    EXPECT_NE(error.server_message().find("2"), std::string::npos) << error.what();
  }
  EXPECT_EQ(client->GetServerInfo().envs_in_use, 2);
  client->Reset(a.env_id, 0);
  EXPECT_EQ(client->Step(a.env_id, 10).info.steps, 1);  // existing instances still serve
  client->CloseEnv(b.env_id);
  const auto c = client->CreateEnv({});
  EXPECT_NE(c.env_id, b.env_id);
}

// On the test's time: the idle one unused for 1.2 s of a 1 s timeout, the busy one used 0.6 s ago.
TEST(EnvServerLimits, IdleInstancesAreClosedAndBusyOnesKept) {
  TestTime time;
  auto options = TestServerOptions();
  options.idle_timeout = std::chrono::milliseconds(1000);
  options.service.now = time.now();
  auto server = StartServer(options);
  auto client = ClientFor(*server);
  const auto idle = client->CreateEnv({});
  const auto busy = client->CreateEnv({});
  client->Reset(busy.env_id, 0);
  time.Advance(std::chrono::milliseconds(600));
  client->Step(busy.env_id, 4000);
  time.Advance(std::chrono::milliseconds(600));
  ASSERT_TRUE(PollUntil([&] { return client->GetServerInfo().envs_in_use == 1; }))
      << "the idle instance was not closed";
  EXPECT_EQ(CodeOf([&] { client->Reset(idle.env_id); }), RpcCode::kNotFound);
  EXPECT_EQ(CodeOf([&] { client->Step(busy.env_id, 4000); }), RpcCode::kOk);
  EXPECT_EQ(client->GetServerInfo().envs_in_use, 1);
}

TEST(EnvServerLimits, APortInUseIsRefusedNotShared) {
  auto first = StartServer();
  auto options = TestServerOptions();
  options.port = first->port();
  try {
    StartServer(options);
    FAIL() << "a second server started on port " << first->port() << ", which the first one uses";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(std::to_string(first->port())), std::string::npos) << error.what();
  }
  EXPECT_EQ(CodeOf([&] { ClientFor(*first)->GetServerInfo(); }), RpcCode::kOk);
}

}  // namespace
}  // namespace sam::testing
