// The real-station assembly end to end: sam_robot_bridge --config as a real process, its station's
// robot the fake Vector gateway on loopback and its camera a recording (a folder of frames of a
// still table rendered by the synthetic tabletop camera), played over gRPC. Reset mirrors the
// recorded table; a Step drives the Vector, and as the recording never shows the robot move, the
// drive ends at timing.action_timeout_s, an ordinary step with the non-movement penalty; without
// the robot in the frames, Reset fails with FAILED_PRECONDITION at timing.reset_timeout_s saying
// what is missing. SIGTERM and SIGINT stop the robot, release its control and exit 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <map>
#include <optional>
#include <string>

#include "robot_bridge/fake_world/synthetic_tabletop_camera.h"
#include "robot_bridge/robots/robot_limits.h"
#include "server/client/env_client.h"
#include "server/harness/server_process.h"
#include "server/sim/config.h"
#include "server/sim/text_values.h"
#include "tests/robot_bridge/robots/fake_vector_server.h"
#include "tests/robot_bridge/stations/push_script.h"
#include "tests/robot_bridge/stations/vector_station_folder.h"
#include "tests/robot_bridge/vision/synthetic_scene.h"

namespace sam::testing {
namespace {

using bridge::testing::FakeVectorServer;

constexpr char kName[] = "Vector-R3C0";
constexpr char kGuid[] = "cmVjb3JkZWQtY2FtZXJh";
constexpr int kRobotTag = 10;  // testing_scene's layout
// Enough frames that the recording outlasts every call of a test even when a frame takes only a
// few milliseconds to decode and track (the bridge reads a folder as fast as it tracks).
constexpr int kRecordedFrames = 1000;

const sim::Pose2 kRobot{-0.2, -0.05, 0.0};
const std::map<int, sim::Pose2> kCubes{{20, {0.15, -0.1, 0.3}}, {24, {-0.05, 0.12, -2.0}}};

// One frame of the test table (synthetic_scene.h: its layout, camera and lens), recorded over and over.
cv::Mat TableFrame(const std::optional<sim::Pose2>& robot) {
  bridge::SyntheticTabletopCamera camera(bridge::testing_scene::Intrinsics(), bridge::testing_scene::Pose(),
                                         bridge::testing_scene::Room(), bridge::testing_scene::Layout());
  return camera.Render(robot, kCubes);
}

VectorStationFiles RecordedStation(const std::string& cert_pem, int gateway_port,
                                   const std::optional<sim::Pose2>& robot, const std::string& timing_yaml) {
  return {.robot_name = kName,
          .guid = kGuid,
          .cert_pem = cert_pem,
          .gateway_port = gateway_port,
          .intrinsics = bridge::testing_scene::Intrinsics(),
          .tags_yaml = bridge::testing_scene::kLayoutYaml,
          .frames = {TableFrame(robot)},
          .frame_count = kRecordedFrames,
          .timing_yaml = timing_yaml};
}

client::EnvClient ClientOf(const service::ServerProcess& bridge) {
  client::EnvClientOptions options;
  options.address = bridge.address();
  return client::EnvClient(options);
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool Zero(const FakeVectorServer::Record& record, std::size_t drive) {
  return record.drives[drive].left_wheel_mmps() == 0.0f && record.drives[drive].right_wheel_mmps() == 0.0f;
}

// After the bridge exited: it stopped the robot (StopAllMotors) and released its control.
void ExpectTheRobotStoppedAndReleased(const FakeVectorServer& gateway) {
  ASSERT_TRUE(gateway.WaitFor([](const FakeVectorServer::Record& r) { return !r.control_stream_open; }));
  const FakeVectorServer::Record record = gateway.record();
  EXPECT_GE(record.stop_all_motors, 1);
  EXPECT_EQ(record.control_releases, 1);
  EXPECT_TRUE(record.control_stream_ended_by_client_writes_done);
  EXPECT_EQ(record.unauthenticated_calls, 0);
}

TEST(RobotBridgeProcess, ARealStationResetsFromItsRecordedCameraAndAStepDrivesTheVectorUntilTheActionTimeout) {
  const bridge::testing::CertificateAndKey tls = bridge::testing::MakeSelfSignedCertificate(kName);
  FakeVectorServer gateway(tls, kGuid);
  constexpr double kActionTimeout_s = 0.5;  // under the controller's 1.5 s without progress: not blocked
  constexpr double kStillTime_s = 0.2;
  const VectorStationFolder station("sam_bridge_recorded_station_test",
                                    RecordedStation(tls.cert_pem, gateway.port(), kRobot,
                                                    "{action_timeout_s: " + sim::FormatDoubleText(kActionTimeout_s) +
                                                        ", still_time_s: " + sim::FormatDoubleText(kStillTime_s) +
                                                        ", reset_timeout_s: 10}"));
  {
    service::ServerProcess bridge(SAM_ROBOT_BRIDGE_BINARY, {"--config", station.config().string()});
    client::EnvClient client = ClientOf(bridge);
    const client::CreatedEnv env = client.CreateEnv(client::EnvRequest{"SmallEmpty", {}, std::nullopt});
    const sim::Observation observation = client.Reset(env.env_id);
    EXPECT_EQ(observation.channels, env.spec.channels);

    // The mirror holds the recorded table: the robot and both cubes where they were rendered.
    std::string camera_view_png;
    const sim::SceneSnapshot scene = client.GetScene(env.env_id, &camera_view_png);
    EXPECT_EQ(camera_view_png.substr(1, 3), "PNG");
    EXPECT_LT(sim::Distance(scene.robot.position(), kRobot.position()), 0.005);
    EXPECT_LT(std::abs(sim::HeadingDifference(scene.robot.heading_rad, kRobot.heading_rad)), 0.03);
    ASSERT_EQ(scene.cubes.size(), kCubes.size());
    for (const auto& [tag, truth] : kCubes) {
      double nearest_m = 1.0;
      for (const sim::CubeState& cube : scene.cubes) {
        nearest_m = std::min(nearest_m, sim::Distance(cube.pose.position(), truth.position()));
      }
      EXPECT_LT(nearest_m, 0.005) << "cube tag " << tag;
    }
    const std::size_t drives_before_step = gateway.record().drives.size();

    // Towards a point on the robot's left: it turns in place (counter-clockwise) first. The
    // recording never shows it turn, so the drive runs to the action timeout; no progress for
    // less than 1.5 s is no collision.
    const sim::EnvConfig config = sim::PresetConfig("SmallEmpty");
    const int action = ActionTowards(config, scene.robot, {kRobot.x_m, kRobot.y_m + 0.2});
    const auto step_start = std::chrono::steady_clock::now();
    const sim::StepInfo info = client.Step(env.env_id, action).info;
    const double step_s = SecondsSince(step_start);
    EXPECT_GE(step_s, kActionTimeout_s + kStillTime_s);
    EXPECT_EQ(info.steps, 1);
    EXPECT_FALSE(info.collision);
    EXPECT_TRUE(info.nonmovement);
    EXPECT_EQ(info.distance_m, 0.0);
    EXPECT_EQ(info.cubes, 0);
    EXPECT_EQ(info.cubes_out_of_play, 0);
    EXPECT_FALSE(info.done);
    EXPECT_NEAR(info.reward, -config.nonmovement_penalty, 1e-3) << "no cube moved: only the penalty";
    EXPECT_GE(info.physics_steps, 2);

    // The gateway got the turn, within the wheel-speed limit, and a zero when the drive ended.
    const FakeVectorServer::Record record = gateway.record();
    ASSERT_GT(record.drives.size(), drives_before_step + 1);
    int turning = 0;
    for (std::size_t k = drives_before_step; k < record.drives.size(); ++k) {
      if (Zero(record, k)) continue;
      ++turning;
      EXPECT_GT(record.drives[k].right_wheel_mmps(), 0.0f) << "drive " << k;
      EXPECT_FLOAT_EQ(record.drives[k].left_wheel_mmps(), -record.drives[k].right_wheel_mmps()) << "drive " << k;
      EXPECT_LE(record.drives[k].right_wheel_mmps(), 1000 * bridge::RobotLimits{}.max_wheel_speed_m_per_s);
    }
    EXPECT_GE(turning, 1);
    EXPECT_TRUE(Zero(record, record.drives.size() - 1));
    EXPECT_EQ(record.stop_all_motors, 0) << "an ended drive zeroes the wheels; only a stop stops all motors";
    EXPECT_TRUE(record.control_stream_open);
    EXPECT_EQ(bridge.Stop(), 0);
  }
  ExpectTheRobotStoppedAndReleased(gateway);
}

TEST(RobotBridgeProcess, ResetOverGrpcSaysTheRobotWasNotSeenWithinTheResetTimeoutAndSigintStopsTheBridge) {
  const bridge::testing::CertificateAndKey tls = bridge::testing::MakeSelfSignedCertificate(kName);
  FakeVectorServer gateway(tls, kGuid);
  constexpr double kResetTimeout_s = 0.5;
  const VectorStationFolder station("sam_bridge_recorded_station_reset_test",
                                    RecordedStation(tls.cert_pem, gateway.port(), std::nullopt,
                                                    "{reset_timeout_s: " + sim::FormatDoubleText(kResetTimeout_s) +
                                                        "}"));
  {
    service::ServerProcess bridge(SAM_ROBOT_BRIDGE_BINARY, {"--config", station.config().string()});
    client::EnvClient client = ClientOf(bridge);
    const client::CreatedEnv env = client.CreateEnv(client::EnvRequest{"SmallEmpty", {}, std::nullopt});
    const auto reset_start = std::chrono::steady_clock::now();
    try {
      client.Reset(env.env_id);
      FAIL() << "Reset returned although the recording never shows the robot";
    } catch (const client::EnvClientError& error) {
      EXPECT_GE(SecondsSince(reset_start), kResetTimeout_s);
      EXPECT_EQ(error.code(), client::RpcCode::kFailedPrecondition) << error.what();
      const std::string& message = error.server_message();
      EXPECT_NE(message.find("the table was not seen set within 0.5 s (timing.reset_timeout_s)"), std::string::npos)
          << message;
      EXPECT_NE(message.find("no robot: its tag " + std::to_string(kRobotTag) + " is unseen"), std::string::npos)
          << message;
      // The room frame and the cubes were seen: only the robot is missing.
      EXPECT_EQ(message.find("no room frame"), std::string::npos) << message;
      EXPECT_EQ(message.find("no cubes"), std::string::npos) << message;
    }
    const FakeVectorServer::Record record = gateway.record();
    for (std::size_t k = 0; k < record.drives.size(); ++k) EXPECT_TRUE(Zero(record, k)) << "drive " << k;
    EXPECT_EQ(bridge.Stop(30.0, SIGINT), 0);
  }
  ExpectTheRobotStoppedAndReleased(gateway);
}

}  // namespace
}  // namespace sam::testing
