// sam_robot_bridge --fake-world as a real process, played over gRPC by a scripted client that
// pushes cubes into the receptacle from the mirror's scene (GetScene): a whole episode through
// camera -> tags -> mirror -> action -> controller -> wheels delivers a cube. With
// SAM_BRIDGE_PICTURES_DIR set, it also writes the pictures of docs/ROBOT.md there. With
// --real-time, a step takes at least its simulated time in wall time.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include "robot_bridge/stations/built_in_stations.h"
#include "server/client/env_client.h"
#include "server/harness/server_process.h"
#include "server/pictures/pictures.h"
#include "server/sim/config.h"
#include "tests/robot_bridge/stations/push_script.h"

namespace sam::testing {
namespace {

// Writes `image`, scaled by `scale`, as `name` into $SAM_BRIDGE_PICTURES_DIR, when it is set.
void KeepPicture(const std::string& name, const cv::Mat& image, double scale = 1.0) {
  const char* folder = std::getenv("SAM_BRIDGE_PICTURES_DIR");
  if (folder == nullptr || image.empty()) return;
  cv::Mat scaled;
  cv::resize(image, scaled, cv::Size(), scale, scale, cv::INTER_AREA);
  pictures::WriteImage(std::string(folder) + "/" + name, scaled);
}

cv::Mat DecodedPng(const std::string& png) {
  return cv::imdecode(cv::Mat(1, static_cast<int>(png.size()), CV_8UC1, const_cast<char*>(png.data())),
                      cv::IMREAD_COLOR);
}

TEST(RobotBridgeProcess, AScriptedClientDeliversACubeInTheFakeWorld) {
  service::ServerProcess bridge(SAM_ROBOT_BRIDGE_BINARY, {"--fake-world"});
  client::EnvClientOptions options;
  options.address = bridge.address();
  client::EnvClient client(options);
  const client::ServerInfo info = client.GetServerInfo();
  ASSERT_EQ(info.env_names, std::vector<std::string>{"SmallEmpty"});
  EXPECT_EQ(info.max_envs, 1);

  const client::CreatedEnv env = client.CreateEnv(client::EnvRequest{"SmallEmpty", {}, std::nullopt});
  const sim::EnvConfig config = sim::PresetConfig("SmallEmpty");
  const sim::Observation first = client.Reset(env.env_id);
  EXPECT_EQ(first.channels, env.spec.channels);

  std::string camera_view_png;
  sim::SceneSnapshot scene = client.GetScene(env.env_id, &camera_view_png);
  ASSERT_GT(camera_view_png.size(), 8u);
  EXPECT_EQ(camera_view_png.substr(1, 3), "PNG");
  const int cubes_at_start = static_cast<int>(scene.cubes.size());
  EXPECT_GE(cubes_at_start, 1);
  KeepPicture("fake_world_camera_reset.png", DecodedPng(camera_view_png), 0.5);
  KeepPicture("mirror_state_reset.png", pictures::StatePicture(first, env.spec.channel_names, std::nullopt, 2));
  std::vector<sim::Vec2> path{scene.robot.position()};

  const auto start = std::chrono::steady_clock::now();
  sim::StepInfo last;
  int steps = 0;
  for (; steps < 40 && last.cumulative_cubes == 0 && !last.done; ++steps) {
    const int action = NextPushAction(config, scene);
    ASSERT_GE(action, 0);
    last = client.Step(env.env_id, action).info;
    EXPECT_EQ(last.steps, steps + 1);
    scene = client.GetScene(env.env_id, &camera_view_png);
    path.push_back(scene.robot.position());
  }
  KeepPicture("fake_world_camera_delivered.png", DecodedPng(camera_view_png), 0.5);
  KeepPicture("mirror_scene_delivered.png", pictures::ScenePicture(scene, path));
  const double seconds_per_step =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / std::max(steps, 1);
  RecordProperty("steps", steps);
  RecordProperty("wall_ms_per_step", static_cast<int>(1000 * seconds_per_step));
  EXPECT_GE(last.cumulative_cubes, 1) << "after " << steps << " steps";
  int removed = 0;
  for (const sim::CubeState& cube : scene.cubes) removed += cube.removed ? 1 : 0;
  EXPECT_GE(removed, last.cumulative_cubes);
  client.CloseEnv(env.env_id);
  EXPECT_EQ(bridge.Stop(), 0);
}

struct TimedStep {
  double wall_s = 0.0;
  int frames = 0;  // the step's control ticks: one camera frame each, at the fake world's frame rate
};

// One Step of `sam_robot_bridge --fake-world --config <config> <flags>`, towards the room's centre,
// timed by the client.
TimedStep OneFakeWorldStep(const std::filesystem::path& config, const std::vector<std::string>& flags) {
  std::vector<std::string> args{"--fake-world", "--config", config.string()};
  args.insert(args.end(), flags.begin(), flags.end());
  service::ServerProcess bridge(SAM_ROBOT_BRIDGE_BINARY, args);
  client::EnvClientOptions options;
  options.address = bridge.address();
  client::EnvClient client(options);
  const client::CreatedEnv env = client.CreateEnv(client::EnvRequest{"SmallEmpty", {}, std::nullopt});
  client.Reset(env.env_id);
  const int action = ActionTowards(sim::PresetConfig("SmallEmpty"), client.GetScene(env.env_id).robot, {0.0, 0.0});
  const auto start = std::chrono::steady_clock::now();
  const sim::StepInfo info = client.Step(env.env_id, action).info;
  const TimedStep step{std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                       info.physics_steps};
  EXPECT_EQ(info.steps, 1);
  EXPECT_EQ(bridge.Stop(), 0);
  return step;
}

TEST(RobotBridgeProcess, WithRealTimeAFakeWorldStepTakesItsSimulatedTimeInWallTime) {
  // The fake world's station with short timings, so that a step lasts about a second.
  const char* tmp = std::getenv("TMPDIR");
  const std::filesystem::path config =
      std::filesystem::path(tmp ? tmp : "/tmp") / ("sam_bridge_real_time_test_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(config) << "stations:\n"
                           "  - name: fake-table\n"
                           "    room: SmallEmpty\n"
                           "    camera: {source: \"0\"}\n"
                           "    tags: tags.yaml\n"
                           "    robot: {driver: simulated}\n"
                           "    timing: {action_timeout_s: 1, still_time_s: 0.2}\n";
  const double frame_period_s = 1.0 / bridge::kFakeWorldFramesPerSecond;
  const TimedStep real_time = OneFakeWorldStep(config, {"--real-time"});
  // The step's simulated time is its frames x the frame period. On the system clock no frame is
  // read before the previous one's time plus a period, nor before the previous one was read, and
  // the first after the Step was sent: its frames 2 .. N alone take (N - 2) periods of wall time.
  ASSERT_GE(real_time.frames, 5) << "a step drives and then waits for a still table";
  EXPECT_GE(real_time.wall_s, (real_time.frames - 2) * frame_period_s) << real_time.frames << " frames";
  // On the simulated clock the same pipeline runs as fast as the machine allows (recorded, not
  // asserted: how fast depends on the machine's load).
  const TimedStep simulated = OneFakeWorldStep(config, {});
  EXPECT_GE(simulated.frames, 5);
  std::filesystem::remove(config);
  RecordProperty("real_time_wall_ms", static_cast<int>(1000 * real_time.wall_s));
  RecordProperty("real_time_simulated_ms", static_cast<int>(1000 * real_time.frames * frame_period_s));
  RecordProperty("simulated_clock_wall_ms", static_cast<int>(1000 * simulated.wall_s));
  RecordProperty("simulated_clock_simulated_ms", static_cast<int>(1000 * simulated.frames * frame_period_s));
}

}  // namespace
}  // namespace sam::testing
