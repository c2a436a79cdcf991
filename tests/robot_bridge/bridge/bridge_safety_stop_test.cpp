// Every safety stop of the bridge reaches the robot, with its cause, within 0.5 s: CloseEnv
// while the robot drives, the idle timeout, a client that goes away mid-Step (unary and
// StepStream), an explicit stop of every robot. (SIGTERM: bridge_contract_test and
// robot_bridge_host_test.)
#include <gtest/gtest.h>

#include <thread>

#include "sam/v1/environment.grpc.pb.h"
#include "tests/robot_bridge/bridge/recording_station.h"
#include "tests/server/test_server.h"

namespace sam::testing {
namespace {

using client::RpcCode;
constexpr double kStopBound_s = 0.5;
constexpr double kLongDrive_s = 20.0;

TEST(BridgeSafetyStop, CloseEnvStopsTheDrivingRobot) {
  BridgeUnderTest bridge = StartBridge({{"table-1", "SmallEmpty"}}, BridgeServerOptions(), kLongDrive_s);
  StepInFlight step(bridge);
  const auto start = std::chrono::steady_clock::now();
  ClientFor(*bridge.server)->CloseEnv(step.env_id());
  const RpcCode step_code = step.Finish();
  const auto stopped = bridge.stations[0]->WaitForStop("CloseEnv", 0.0);
  ASSERT_TRUE(stopped.has_value());
  EXPECT_LT(SecondsBetween(start, *stopped), kStopBound_s);
  EXPECT_EQ(step_code, RpcCode::kUnavailable);
  EXPECT_EQ(bridge.pool->free_count(), 1);
}

TEST(BridgeSafetyStop, AnExplicitStopStopsTheRobotAndEndsItsStep) {
  BridgeUnderTest bridge = StartBridge({{"table-1", "SmallEmpty"}}, BridgeServerOptions(), kLongDrive_s);
  StepInFlight step(bridge);
  const auto start = std::chrono::steady_clock::now();
  bridge.pool->StopAllRobots("operator stop");
  EXPECT_EQ(step.Finish(), RpcCode::kUnavailable);
  EXPECT_LT(SecondsBetween(start, std::chrono::steady_clock::now()), kStopBound_s) << "the Step ended";
  const auto stopped = bridge.stations[0]->WaitForStop("operator stop", 0.0);
  ASSERT_TRUE(stopped.has_value());
  EXPECT_LT(SecondsBetween(start, *stopped), kStopBound_s);
  // The instance keeps its station (a later Step may drive again).
  EXPECT_EQ(bridge.pool->free_count(), 0);
}

TEST(BridgeSafetyStop, TheIdleTimeoutStopsTheRobotAndFreesTheStation) {
  auto options = BridgeServerOptions();
  options.idle_timeout = std::chrono::milliseconds(300);
  BridgeUnderTest bridge = StartBridge({{"table-1", "SmallEmpty"}}, options);
  auto client = ClientFor(*bridge.server);
  const auto created = client->CreateEnv({});
  client->Reset(created.env_id);
  const auto last_call = std::chrono::steady_clock::now();
  const auto stopped = bridge.stations[0]->WaitForStop("idle timeout", 5.0);
  ASSERT_TRUE(stopped.has_value());
  EXPECT_LT(SecondsBetween(last_call, *stopped), 0.3 + kStopBound_s);
  // Not before the timeout (less the time the Reset's answer took to arrive here).
  EXPECT_GE(SecondsBetween(last_call, *stopped), 0.25);
  EXPECT_EQ(CodeOf([&] { client->Step(created.env_id, 0); }), RpcCode::kNotFound);
  // Released on the instance's worker just after.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (bridge.pool->free_count() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(bridge.pool->free_count(), 1);
}

TEST(BridgeSafetyStop, AClientGoneMidStepStopsTheRobot) {
  BridgeUnderTest bridge = StartBridge({{"table-1", "SmallEmpty"}}, BridgeServerOptions(), kLongDrive_s);
  client::EnvClientOptions impatient;
  impatient.address = bridge.server->address();
  impatient.call_timeout = std::chrono::milliseconds(1000);
  auto client = std::make_shared<client::EnvClient>(impatient);
  const auto created = client->CreateEnv({});
  client->Reset(created.env_id);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(CodeOf([&] { client->Step(created.env_id, 100); }), RpcCode::kDeadlineExceeded);
  const auto gone = std::chrono::steady_clock::now();
  const auto stopped = bridge.stations[0]->WaitForStop("client gone mid-Step", 2.0);
  ASSERT_TRUE(stopped.has_value());
  EXPECT_LT(SecondsBetween(start, *stopped), 1.0 + kStopBound_s);
  EXPECT_LT(SecondsBetween(gone, *stopped), kStopBound_s);
  // The station stays claimed by its instance, which steps again once its client is back.
  EXPECT_EQ(bridge.pool->free_count(), 0);
}

TEST(BridgeSafetyStop, AClientGoneMidStepStreamStopsTheRobot) {
  BridgeUnderTest bridge = StartBridge({{"table-1", "SmallEmpty"}}, BridgeServerOptions(), kLongDrive_s);
  auto client = ClientFor(*bridge.server);
  const auto created = client->CreateEnv({});
  client->Reset(created.env_id);
  auto stub =
      v1::Environment::NewStub(grpc::CreateChannel(bridge.server->address(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  auto stream = stub->StepStream(&context);
  v1::StepRequest request;
  request.set_env_id(created.env_id);
  request.set_action(100);
  ASSERT_TRUE(stream->Write(request));
  ASSERT_TRUE(bridge.stations[0]->WaitUntilDriving(10.0));
  const auto start = std::chrono::steady_clock::now();
  context.TryCancel();
  const auto stopped = bridge.stations[0]->WaitForStop("client gone mid-StepStream", 2.0);
  ASSERT_TRUE(stopped.has_value());
  EXPECT_LT(SecondsBetween(start, *stopped), kStopBound_s);
  EXPECT_FALSE(stream->Finish().ok());
}

}  // namespace
}  // namespace sam::testing
