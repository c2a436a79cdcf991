// sam_robot_bridge --fake-world as a real process, played over gRPC by a scripted client that
// pushes cubes into the receptacle from the mirror's scene (GetScene): a whole episode through
// camera -> tags -> mirror -> action -> controller -> wheels delivers a cube. With
// SAM_BRIDGE_PICTURES_DIR set, it also writes the pictures of docs/ROBOT.md there.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdlib>
#include <memory>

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

}  // namespace
}  // namespace sam::testing
