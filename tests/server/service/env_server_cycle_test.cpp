// The full create/reset/step/close cycle through a real server on loopback, and observations
// byte-identical to the in-process simulation for the same seed and actions.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "sam/v1/environment.grpc.pb.h"
#include "server/client/env_config_wire.h"
#include "server/sim/config.h"
#include "server/sim/environment.h"
#include "tests/server/test_server.h"

namespace sam::testing {
namespace {

bool SameBytes(const sim::Observation& a, const sim::Observation& b) {
  return a.channels == b.channels && a.height == b.height && a.width == b.width && a.data.size() == b.data.size() &&
         std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)) == 0;
}

TEST(EnvServerCycle, CreateResetStepCloseThroughGrpc) {
  auto server = StartServer();
  auto client = ClientFor(*server);
  client->Connect();

  const client::ServerInfo info = client->GetServerInfo();
  EXPECT_EQ(info.protocol_version, 1);
  EXPECT_EQ(info.default_env_name, "SmallEmpty");
  EXPECT_EQ(info.env_names, sim::PresetNames());
  EXPECT_EQ(info.max_envs, 32);
  EXPECT_EQ(info.envs_in_use, 0);

  const client::CreatedEnv created = client->CreateEnv({"SmallEmpty", {}, 5});
  EXPECT_FALSE(created.env_id.empty());
  EXPECT_EQ(created.spec.channels, 4);
  EXPECT_EQ(created.spec.height, 96);
  EXPECT_EQ(created.spec.width, 96);
  EXPECT_EQ(created.spec.num_actions, 96 * 96);
  EXPECT_EQ(created.spec.channel_names.size(), 4u);
  EXPECT_EQ(created.spec.action_kind, sim::ActionKind::kSpatialMap);
  EXPECT_EQ(client->GetServerInfo().envs_in_use, 1);

  const sim::Observation first = client->Reset(created.env_id, 11);
  ASSERT_EQ(first.data.size(), 4u * 96 * 96);
  const sim::StepResult step = client->Step(created.env_id, 48 * 96 + 48);
  EXPECT_EQ(step.observation.data.size(), 4u * 96 * 96);
  EXPECT_EQ(step.info.steps, 1);
  EXPECT_GE(step.info.distance_m, 0.0);
  EXPECT_DOUBLE_EQ(step.info.cumulative_reward, step.info.reward);

  client->CloseEnv(created.env_id);
  EXPECT_EQ(client->GetServerInfo().envs_in_use, 0);
  EXPECT_EQ(CodeOf([&] { client->Step(created.env_id, 0); }), client::RpcCode::kNotFound);
}

TEST(EnvServerCycle, ObservationsAreByteIdenticalToInProcessSimulation) {
  auto server = StartServer();
  auto client = ClientFor(*server);

  sim::EnvConfig config = sim::PresetConfig("SmallColumns");
  config.random_seed = 21;
  sim::Environment local(config);
  client::RemoteEnvironment remote(client, {"SmallColumns", {}, 21});
  ASSERT_EQ(remote.spec().num_actions, local.spec().num_actions);

  std::mt19937 generator(1234);
  std::uniform_int_distribution<int> pick(0, local.spec().num_actions - 1);
  // One reseeded episode, then one that continues the instance's own generator.
  for (std::optional<std::uint64_t> seed : {std::optional<std::uint64_t>(3), std::optional<std::uint64_t>()}) {
    ASSERT_TRUE(SameBytes(local.Reset(seed), remote.Reset(seed)));
    for (int i = 0; i < 12; ++i) {
      const int action = pick(generator);
      const sim::StepResult expected = local.Step(action);
      const sim::StepResult got = remote.Step(action);
      ASSERT_TRUE(SameBytes(expected.observation, got.observation)) << "step " << i;
      EXPECT_EQ(got.info.reward, expected.info.reward);
      EXPECT_EQ(got.info.done, expected.info.done);
      EXPECT_EQ(got.info.truncated, expected.info.truncated);
      EXPECT_EQ(got.info.ministeps, expected.info.ministeps);
      EXPECT_EQ(got.info.distance_m, expected.info.distance_m);
      EXPECT_EQ(got.info.cubes, expected.info.cubes);
      EXPECT_EQ(got.info.cumulative_cubes, expected.info.cumulative_cubes);
      EXPECT_EQ(got.info.cumulative_distance_m, expected.info.cumulative_distance_m);
      EXPECT_EQ(got.info.cumulative_reward, expected.info.cumulative_reward);
      EXPECT_EQ(got.info.collision, expected.info.collision);
      EXPECT_EQ(got.info.inactivity, expected.info.inactivity);
      EXPECT_EQ(got.info.steps, expected.info.steps);
      if (expected.info.done) break;
    }
  }
}

TEST(EnvServerCycle, StepStreamAnswersInOrderAndMatchesUnarySteps) {
  auto server = StartServer();
  auto client = ClientFor(*server);
  client::RemoteEnvironment unary(client, {"SmallEmpty", {}, 8});
  client::RemoteEnvironment streamed(client, {"SmallEmpty", {}, 8});
  unary.Reset(2);
  streamed.Reset(2);
  auto stream = client->OpenStepStream(streamed.env_id());
  const int actions[] = {100, 4000, 9000, 48 * 96 + 60, 5};
  for (int action : actions) {
    const sim::StepResult expected = unary.Step(action);
    const sim::StepResult got = stream->Step(action);
    ASSERT_TRUE(SameBytes(expected.observation, got.observation));
    EXPECT_EQ(got.info.steps, expected.info.steps);
    EXPECT_EQ(got.info.reward, expected.info.reward);
  }
  stream->Finish();
}

TEST(EnvServerCycle, GetSceneIsTheSimulationsOwnScene) {
  auto server = StartServer();
  auto client = ClientFor(*server);
  sim::EnvConfig config = sim::PresetConfig("LargeColumns");
  config.random_seed = 5;
  sim::Environment local(config);
  client::RemoteEnvironment remote(client, {"LargeColumns", {}, 5});
  EXPECT_EQ(CodeOf([&] { client->GetScene(remote.env_id()); }), client::RpcCode::kFailedPrecondition);
  local.Reset(5);
  remote.Reset(5);
  local.Step(4000);
  remote.Step(4000);
  const sim::SceneSnapshot expected = *local.Scene();
  const sim::SceneSnapshot got = client->GetScene(remote.env_id());
  EXPECT_EQ(got.room_length_m, expected.room_length_m);
  EXPECT_EQ(got.room_width_m, expected.room_width_m);
  EXPECT_EQ(got.receptacle_center_m, expected.receptacle_center_m);
  EXPECT_EQ(got.robot.x_m, expected.robot.x_m);
  EXPECT_EQ(got.robot.heading_rad, expected.robot.heading_rad);
  ASSERT_EQ(got.cubes.size(), expected.cubes.size());
  for (std::size_t c = 0; c < got.cubes.size(); ++c) {
    EXPECT_EQ(got.cubes[c].pose.y_m, expected.cubes[c].pose.y_m);
    EXPECT_EQ(got.cubes[c].removed, expected.cubes[c].removed);
  }
  ASSERT_EQ(got.obstacles.size(), expected.obstacles.size());
  EXPECT_GT(got.obstacles.size(), 4u);  // walls, fillets, columns
  EXPECT_EQ(got.obstacles[3].polygon_m, expected.obstacles[3].polygon_m);
  EXPECT_EQ(CodeOf([&] { client->GetScene("env-missing"); }), client::RpcCode::kNotFound);
}

TEST(EnvServerCycle, InstancesReportThePresetTheyWereBuiltFrom) {
  auto options = TestServerOptions();
  options.service.default_env_name = "LargeColumns";
  auto server = StartServer(options);
  auto stub = v1::Environment::NewStub(grpc::CreateChannel(server->address(), grpc::InsecureChannelCredentials()));
  auto create = [&](const v1::EnvConfig& config) {
    v1::CreateEnvRequest request;
    *request.mutable_config() = config;
    grpc::ClientContext context;
    v1::CreateEnvResponse response;
    EXPECT_TRUE(stub->CreateEnv(&context, request, &response).ok());
    return response.config();
  };
  // Every SmallEmpty knob as a typed field and no name, as a learner sends it.
  v1::EnvConfig small_empty_knobs;
  wire::EnvConfigToProto(sim::PresetConfig("SmallEmpty"), &small_empty_knobs);
  const v1::EnvConfig reported = create(small_empty_knobs);
  EXPECT_EQ(reported.env_name(), "SmallEmpty") << "not the server's --env";
  EXPECT_EQ(reported.room_width(), 0.5);
  EXPECT_EQ(create(v1::EnvConfig()).env_name(), "LargeColumns");  // nothing given: the default
  v1::EnvConfig named;
  named.set_env_name("SmallColumns");
  named.set_num_cubes(3);
  EXPECT_EQ(create(named).env_name(), "SmallColumns");
}

TEST(EnvServerCycle, ConfigOverridesReachTheSimulation) {
  auto server = StartServer();
  auto client = ClientFor(*server);
  const client::CreatedEnv steering = client->CreateEnv({"SmallEmpty",
                                                         {{"use_steering_commands", "true"},
                                                          {"steering_commands_num_turns", "18"},
                                                          {"fixed_step_size", "0.25"},
                                                          {"use_position_channel", "true"}},
                                                         std::nullopt});
  EXPECT_EQ(steering.spec.action_kind, sim::ActionKind::kSteeringCommands);
  EXPECT_EQ(steering.spec.num_actions, 18);
  EXPECT_EQ(steering.spec.channels, 6);
  const client::CreatedEnv no_path_channel =
      client->CreateEnv({"", {{"use_shortest_path_channel", "false"}}, std::nullopt});
  EXPECT_EQ(no_path_channel.spec.channels, 3);
}

}  // namespace
}  // namespace sam::testing
