// The bridge served over a real loopback server passes the server's contract: the status
// codes (unknown env_id, bad config, no free station, no matching station, Step before Reset,
// bad action), the health and reflection services, token auth and the drain on shutdown.
#include <gtest/gtest.h>

#include <thread>

#include "tests/robot_bridge/bridge/recording_station.h"
#include "tests/server/test_server.h"

namespace sam::testing {
namespace {

using client::RpcCode;

TEST(BridgeContract, ServerInfoListsTheStationsRooms) {
  BridgeUnderTest bridge = StartBridge({{"table-1", "SmallEmpty"}, {"table-2", "LargeColumns"}});
  const client::ServerInfo info = ClientFor(*bridge.server)->GetServerInfo();
  EXPECT_EQ(info.env_names, (std::vector<std::string>{"SmallEmpty", "LargeColumns"}));
  EXPECT_EQ(info.default_env_name, "SmallEmpty");
}

TEST(BridgeContract, AnEpisodeRunsOnAClaimedStation) {
  BridgeUnderTest bridge = StartBridge({{"table-1", "SmallEmpty"}});
  auto client = ClientFor(*bridge.server);
  const client::CreatedEnv created = client->CreateEnv({"", {}, std::nullopt});
  EXPECT_EQ(bridge.pool->free_count(), 0);
  EXPECT_EQ(CodeOf([&] { client->Step(created.env_id, 0); }), RpcCode::kFailedPrecondition);
  EXPECT_EQ(CodeOf([&] { client->GetScene(created.env_id); }), RpcCode::kFailedPrecondition);
  const sim::Observation observation = client->Reset(created.env_id);
  EXPECT_EQ(observation.channels, created.spec.channels);
  EXPECT_EQ(CodeOf([&] { client->Step(created.env_id, created.spec.num_actions); }), RpcCode::kInvalidArgument);
  const sim::StepResult result = client->Step(created.env_id, created.spec.num_actions / 2);
  EXPECT_EQ(result.info.steps, 1);
  std::string camera_view;
  const sim::SceneSnapshot scene = client->GetScene(created.env_id, &camera_view);
  EXPECT_GT(scene.room_length_m, 0.0);
  EXPECT_EQ(camera_view, "camera view of a recording station");
  client->CloseEnv(created.env_id);
  EXPECT_EQ(bridge.pool->free_count(), 1);
  EXPECT_EQ(bridge.stations[0]->stop_causes(), (std::vector<std::string>{"CloseEnv", "station released"}));
}

TEST(BridgeContract, StatusCodesOfTheContract) {
  BridgeUnderTest bridge = StartBridge({{"table-1", "SmallEmpty"}, {"table-2", "LargeColumns"}});
  auto client = ClientFor(*bridge.server);
  // Unknown env_id.
  EXPECT_EQ(CodeOf([&] { client->Reset("env-ghost"); }), RpcCode::kNotFound);
  EXPECT_EQ(CodeOf([&] { client->Step("env-ghost", 0); }), RpcCode::kNotFound);
  EXPECT_EQ(CodeOf([&] { client->CloseEnv("env-ghost"); }), RpcCode::kNotFound);
  EXPECT_EQ(CodeOf([&] { client->GetScene("env-ghost"); }), RpcCode::kNotFound);
  // A bad config claims nothing.
  EXPECT_EQ(CodeOf([&] {
              client->CreateEnv({"SmallEmpty", {{"num_cubes", "many"}}, std::nullopt});
            }),
            RpcCode::kInvalidArgument);
  EXPECT_EQ(bridge.pool->free_count(), 2);
  // No station has the room: INVALID_ARGUMENT naming the stations.
  try {
    client->CreateEnv({"SmallDivider", {}, std::nullopt});
    FAIL();
  } catch (const client::EnvClientError& error) {
    EXPECT_EQ(error.code(), RpcCode::kInvalidArgument);
    EXPECT_NE(error.server_message().find("table-1 (room SmallEmpty), table-2 (room LargeColumns)"), std::string::npos)
        << error.what();
  }
  EXPECT_EQ(CodeOf([&] {
              client->CreateEnv({"SmallColumns", {}, std::nullopt});
            }),
            RpcCode::kInvalidArgument)
      << "a preset no station has";
  // Every station of the room claimed: RESOURCE_EXHAUSTED, until one is closed.
  const auto held = client->CreateEnv({"LargeColumns", {}, std::nullopt});
  try {
    client->CreateEnv({"LargeColumns", {}, std::nullopt});
    FAIL();
  } catch (const client::EnvClientError& error) {
    EXPECT_EQ(error.code(), RpcCode::kResourceExhausted);
    EXPECT_NE(error.server_message().find("table-2"), std::string::npos) << error.what();
  }
  EXPECT_EQ(bridge.server->service().instances_in_use(), 1) << "a refused create holds no capacity";
  client->CloseEnv(held.env_id);
  EXPECT_NO_THROW(client->CreateEnv({"LargeColumns", {}, std::nullopt}));
}

TEST(BridgeContract, HealthAndReflectionAnswerWithoutAToken) {
  auto options = BridgeServerOptions();
  options.service.token = "probe-needs-no-token";
  BridgeUnderTest bridge = StartBridge({{"table-1", "SmallEmpty"}}, options);
  const auto channel = grpc::CreateChannel(bridge.server->address(), grpc::InsecureChannelCredentials());
  std::string response;
  const grpc::Status health = RawUnaryCall(channel, "/grpc.health.v1.Health/Check", "", &response);
  ASSERT_TRUE(health.ok()) << health.error_message();
  EXPECT_EQ(response, std::string("\x08\x01", 2));  // SERVING
  const grpc::Status reflection =
      RawStreamOneMessage(channel, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
                          std::string("\x3a\x00", 2), &response);
  ASSERT_TRUE(reflection.ok()) << reflection.error_message();
  EXPECT_NE(response.find("sam.v1.Environment"), std::string::npos);
}

TEST(BridgeContract, TokensAuthenticateAndAStationBelongsToTheTokenThatClaimedIt) {
  auto options = BridgeServerOptions();
  options.service.named_tokens = {{"alice", "alice-secret"}, {"bob", "bob-secret"}};
  BridgeUnderTest bridge = StartBridge({{"table-1", "SmallEmpty"}}, options);
  EXPECT_EQ(CodeOf([&] { ClientFor(*bridge.server)->GetServerInfo(); }), RpcCode::kUnauthenticated);
  EXPECT_EQ(CodeOf([&] { ClientFor(*bridge.server, "guess")->CreateEnv({}); }), RpcCode::kUnauthenticated);
  auto alice = ClientFor(*bridge.server, "alice-secret");
  auto bob = ClientFor(*bridge.server, "bob-secret");
  const auto created = alice->CreateEnv({});
  EXPECT_EQ(CodeOf([&] { bob->Reset(created.env_id); }), RpcCode::kPermissionDenied);
  EXPECT_EQ(CodeOf([&] { bob->CloseEnv(created.env_id); }), RpcCode::kPermissionDenied);
  EXPECT_EQ(bridge.pool->free_count(), 0);
  alice->CloseEnv(created.env_id);
  EXPECT_EQ(bridge.pool->free_count(), 1);
}

TEST(BridgeContract, ShutdownStopsTheRobotsAtOnceThenDrains) {
  BridgeUnderTest bridge = StartBridge({{"table-1", "SmallEmpty"}}, BridgeServerOptions(), /*drive_s=*/20.0);
  StepInFlight step(bridge);
  const auto start = std::chrono::steady_clock::now();
  std::thread shutdown([&] { bridge.server->Shutdown(std::chrono::milliseconds(5000), "SIGTERM"); });
  const auto stopped = bridge.stations[0]->WaitForStop("SIGTERM", 2.0);
  shutdown.join();
  const RpcCode step_code = step.Finish();
  ASSERT_TRUE(stopped.has_value());
  EXPECT_LT(SecondsBetween(start, *stopped), 0.5);
  EXPECT_LT(SecondsBetween(start, std::chrono::steady_clock::now()), 2.0) << "the stopped step ends the drain";
  EXPECT_EQ(step_code, RpcCode::kUnavailable);
  EXPECT_EQ(bridge.server->service().instances_in_use(), 0);
  EXPECT_EQ(bridge.pool->free_count(), 1);
}

}  // namespace
}  // namespace sam::testing
