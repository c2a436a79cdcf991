// sam_robot_bridge's main (RunRobotBridge) in this process: bad flags and configs exit with 2,
// --fake-world takes its stations from the assembly and runs them on a simulated clock (with
// --real-time on the system clock), and a real SIGTERM or SIGINT stops the driving robot within
// 0.5 s, drains and exits 0.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "robot_bridge/bridge/robot_bridge_host.h"
#include "server/harness/server_process.h"
#include "tests/robot_bridge/bridge/recording_station.h"
#include "tests/server/test_server.h"

namespace sam::testing {
namespace {

int RunWithFlags(std::vector<std::string> args, const bridge::StationAssembly& assembly) {
  args.insert(args.begin(), "sam_robot_bridge");
  std::vector<char*> argv;
  for (auto& arg : args) argv.push_back(arg.data());
  return bridge::RunRobotBridge(static_cast<int>(argv.size()), argv.data(), assembly);
}

std::string WriteConfig(const std::string& name, const std::string& text) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string path = std::string(tmp != nullptr ? tmp : "/tmp") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

const char* const kOneStation =
    "stations:\n  - name: table-1\n    room: SmallEmpty\n    camera: {source: \"0\"}\n    tags: tags.yaml\n"
    "    robot: {driver: simulated}\n";

// Makes RecordingStations (logging to `robot`) and remembers what it was asked.
struct RecordingAssembly {
  std::shared_ptr<RobotLog> robot = std::make_shared<RobotLog>();
  std::atomic<bool> made{false};
  std::atomic<bool> fake_world{false};
  std::atomic<bool> simulated_clock{false};
  double drive_s = 20.0;

  bridge::StationAssembly Assembly() {
    bridge::StationAssembly assembly;
    assembly.make_station = [this](const bridge::StationConfig&, const bridge::StationRunOptions& options,
                                   bridge::Clock& clock) {
      auto station = std::make_unique<RecordingStation>(drive_s, robot);
      made = true;
      fake_world = options.fake_world;
      simulated_clock = dynamic_cast<bridge::SimulatedClock*>(&clock) != nullptr;
      return station;
    };
    assembly.fake_world_config = [] {
      bridge::BridgeConfig config;
      bridge::StationConfig station;
      station.name = "fake-table";
      station.room = "SmallColumns";
      config.stations.push_back(station);
      return config;
    };
    return assembly;
  }
};

std::shared_ptr<client::EnvClient> WaitForBridge(int port) {
  client::EnvClientOptions options;
  options.address = "127.0.0.1:" + std::to_string(port);
  auto client = std::make_shared<client::EnvClient>(options);
  client->Connect();
  return client;
}

TEST(RobotBridgeHost, HelpExplainsTheBridgeAndTheServerFlags) {
  RecordingAssembly recording;
  std::ostringstream help;
  std::streambuf* const stdout_buffer = std::cout.rdbuf(help.rdbuf());
  const int code = RunWithFlags({"--help"}, recording.Assembly());
  std::cout.rdbuf(stdout_buffer);
  EXPECT_EQ(code, 0);
  for (const char* flag : {"--config", "--fake-world", "--real-time", "--port", "--host", "--env", "--max-envs",
                           "--idle-timeout", "--token", "--token-file", "--tls-cert", "--log-level"}) {
    EXPECT_NE(help.str().find(flag), std::string::npos) << flag << " missing from:\n" << help.str();
  }
  EXPECT_NE(help.str().find("50052"), std::string::npos) << "the bridge's default port";
}

TEST(RobotBridgeHost, BadFlagsAndConfigsDoNotStart) {
  RecordingAssembly recording;
  EXPECT_EQ(RunWithFlags({"--port", "0"}, recording.Assembly()), 2) << "neither --config nor --fake-world";
  EXPECT_NE(RunWithFlags({"--config", "/no/such/bridge.yaml"}, recording.Assembly()), 0);
  EXPECT_NE(RunWithFlags({"--real-time"}, recording.Assembly()), 0) << "--real-time needs --fake-world";
  const std::string bad_room = WriteConfig("bad_room.yaml", "stations:\n  - name: t\n    room: NoRoom\n");
  EXPECT_EQ(RunWithFlags({"--config", bad_room}, recording.Assembly()), 2);
  EXPECT_FALSE(recording.made);
}

// SIGTERM and SIGINT (Ctrl-C) stop the bridge alike.
class RobotBridgeHostStopSignal : public ::testing::TestWithParam<int> {};

TEST_P(RobotBridgeHostStopSignal, StopsTheDrivingRobotDrainsAndExitsZero) {
  const int signal_number = GetParam();
  const std::string signal_name = signal_number == SIGTERM ? "SIGTERM" : "SIGINT";
  RecordingAssembly recording;
  const std::string config = WriteConfig("one_station.yaml", kOneStation);
  const int port = service::FreeLoopbackPort();
  std::atomic<int> exit_code{-1};
  std::thread bridge([&] {
    exit_code = RunWithFlags({"--config", config, "--port", std::to_string(port), "--stats-interval", "0"},
                             recording.Assembly());
  });
  auto client = WaitForBridge(port);
  const client::ServerInfo info = client->GetServerInfo();
  EXPECT_EQ(info.env_names, std::vector<std::string>{"SmallEmpty"});
  EXPECT_EQ(info.max_envs, 1) << "capacity defaults to the number of stations";
  EXPECT_FALSE(recording.fake_world);
  EXPECT_FALSE(recording.simulated_clock);
  const auto created = client->CreateEnv({});
  client->Reset(created.env_id);
  std::thread stepper([&] { CodeOf([&] { client->Step(created.env_id, 100); }); });
  RobotLog* station = recording.robot.get();
  ASSERT_TRUE(station->WaitUntilDriving(10.0));
  const auto start = std::chrono::steady_clock::now();
  kill(getpid(), signal_number);
  const auto stopped = station->WaitForStop(signal_name, 2.0);
  stepper.join();
  bridge.join();
  ASSERT_TRUE(stopped.has_value()) << "no stop caused by " << signal_name;
  EXPECT_LT(SecondsBetween(start, *stopped), 0.5);
  EXPECT_EQ(exit_code, 0);
  EXPECT_EQ(station->stop_causes().back(), "sam_robot_bridge exiting");
}

INSTANTIATE_TEST_SUITE_P(SigtermAndSigint, RobotBridgeHostStopSignal, ::testing::Values(SIGTERM, SIGINT),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGTERM ? "Sigterm" : "Sigint");
                         });

// --fake-world runs on a simulated clock, and with --real-time on the system's.
TEST(RobotBridgeHost, TheFakeWorldServesTheAssemblysStationsOnASimulatedClockOrInRealTime) {
  for (const bool real_time : {false, true}) {
    SCOPED_TRACE(real_time ? "--fake-world --real-time" : "--fake-world");
    RecordingAssembly recording;
    const int port = service::FreeLoopbackPort();
    std::vector<std::string> flags{"--fake-world", "--port", std::to_string(port), "--stats-interval", "0"};
    if (real_time) flags.push_back("--real-time");
    std::atomic<int> exit_code{-1};
    std::thread bridge([&] { exit_code = RunWithFlags(flags, recording.Assembly()); });
    auto client = WaitForBridge(port);
    EXPECT_EQ(client->GetServerInfo().default_env_name, "SmallColumns");
    EXPECT_TRUE(recording.fake_world);
    EXPECT_EQ(recording.simulated_clock, !real_time);
    kill(getpid(), SIGINT);
    bridge.join();
    EXPECT_EQ(exit_code, 0);
    EXPECT_EQ(recording.robot->stop_causes().back(), "sam_robot_bridge exiting");
  }
}

}  // namespace
}  // namespace sam::testing
