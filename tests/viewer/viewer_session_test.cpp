// The viewer's session against a real in-process sam_env_server: a clicked pixel (r, c) steps
// the server with action r * width + c, the greedy action is the model's argmax, the token is
// passed on, and errors of the server come back with their code while the session goes on.
#include <gtest/gtest.h>

#include <unistd.h>
#include <chrono>
#include <filesystem>
#include <thread>

#include "learner/q_networks/torchscript_policy.h"
#include "tests/server/test_server.h"
#include "tests/viewer/tiny_policy.h"
#include "viewer/viewer_session.h"

namespace sam::viewer {
namespace {

namespace fs = std::filesystem;

// The tests' tiny policy, exported once per process.
const std::string& TinyPolicyPath() {
  static const std::string path = [] {
    const fs::path file = fs::temp_directory_path() / ("sam_viewer_test_policy_" + std::to_string(::getpid()) + ".pt");
    WriteTinyPolicy(file.string());
    return file.string();
  }();
  return path;
}

std::unique_ptr<learner::TorchScriptPolicy> TinyPolicy() {
  return std::make_unique<learner::TorchScriptPolicy>(TinyPolicyPath(), 4, 96, 96, "cpu");
}

SessionOptions Seeded(std::uint64_t seed) {
  SessionOptions options;
  options.seed = seed;
  options.run_interval = std::chrono::milliseconds(10);
  return options;
}

class ViewerSessionTest : public ::testing::Test {
 protected:
  static void TearDownTestSuite() { fs::remove(TinyPolicyPath()); }
  std::unique_ptr<service::EnvServer> server_ = testing::StartServer();
  std::shared_ptr<client::EnvClient> client_ = testing::ClientFor(*server_);
};

TEST_F(ViewerSessionTest, AClickedPixelStepsTheServerWithRowTimesWidthPlusCol) {
  ViewerSession session(client_, Seeded(11));
  const auto before = session.State();
  EXPECT_EQ(before.at("total_steps"), 0);
  EXPECT_TRUE(before.at("last_action").is_null());
  EXPECT_EQ(before.at("spec").at("action_kind"), "spatial_map");

  const int row = 20, col = 70;
  const auto after = session.StepPixel(row, col);
  EXPECT_EQ(after.at("last_action").at("action"), row * 96 + col);
  EXPECT_EQ(after.at("last_action").at("pixel"), nlohmann::json::array({row, col}));
  EXPECT_EQ(after.at("last_action").at("how"), "pixel");
  EXPECT_EQ(after.at("info").at("steps"), 1);
  EXPECT_EQ(after.at("totals").at("steps"), 1);
  EXPECT_GT(after.at("version").get<int>(), before.at("version").get<int>());

  // The same seed and action on a second instance: the server put the robot where the click said.
  const auto reference = client_->CreateEnv({});
  client_->Reset(reference.env_id, 11);
  const auto stepped = client_->Step(reference.env_id, row * 96 + col);
  const auto scene = client_->GetScene(reference.env_id);
  EXPECT_DOUBLE_EQ(after.at("robot").at("x_m").get<double>(), scene.robot.x_m);
  EXPECT_DOUBLE_EQ(after.at("robot").at("y_m").get<double>(), scene.robot.y_m);
  EXPECT_DOUBLE_EQ(after.at("info").at("distance_m").get<double>(), stepped.info.distance_m);
  EXPECT_NE(after.at("robot"), before.at("robot"));
  // ...and the instance the viewer drives is at the same place on the server.
  const auto viewed = client_->GetScene(after.at("env_id").get<std::string>());
  EXPECT_DOUBLE_EQ(viewed.robot.x_m, scene.robot.x_m);

  for (int k = 0; k < 4; ++k) {
    const auto png = session.ChannelPng(k);
    ASSERT_GT(png.size(), 8u);
    EXPECT_EQ(png[1], 'P');
  }
  EXPECT_GT(session.ScenePng().size(), 8u);
  EXPECT_TRUE(session.CameraPng().empty());      // the simulator has no camera view
  EXPECT_THROW(session.QMapPng(), ViewerError);  // no model
}

TEST_F(ViewerSessionTest, GreedyTakesTheModelsArgmaxAndRunningStepsOnItsOwn) {
  ViewerSession session(client_, Seeded(5));
  EXPECT_THROW(session.StepGreedy(), ViewerError);
  EXPECT_THROW(session.SetRunning(true), ViewerError);
  session.SetModel(TinyPolicy(), "tiny.pt");

  // The argmax of the same network on the same first observation.
  const auto reference = client_->CreateEnv({});
  const auto observation = client_->Reset(reference.env_id, 5);
  auto policy = TinyPolicy();
  const auto q = policy->QValues(observation.data.data(), 1);
  const int expected = learner::Argmax(q.data(), static_cast<int>(q.size()));

  const auto state = session.State();
  EXPECT_EQ(state.at("model"), "tiny.pt");
  EXPECT_EQ(state.at("greedy").at("action"), expected);
  EXPECT_NEAR(state.at("greedy").at("q").get<double>(), q[expected], 1e-5);
  const auto png = session.QMapPng();
  EXPECT_EQ(png.at(1), 'P');

  const auto after = session.StepGreedy();
  EXPECT_EQ(after.at("last_action").at("action"), expected);
  EXPECT_EQ(after.at("last_action").at("how"), "greedy");
  const auto stepped = client_->Step(reference.env_id, expected);
  EXPECT_DOUBLE_EQ(after.at("info").at("distance_m").get<double>(), stepped.info.distance_m);

  session.SetRunning(true);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (session.State().at("total_steps").get<int>() < 3 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  session.SetRunning(false);
  const auto ran = session.State();
  EXPECT_GE(ran.at("total_steps").get<int>(), 3);
  EXPECT_FALSE(ran.at("running").get<bool>());
  EXPECT_TRUE(ran.at("error").is_null()) << ran.at("error");
}

TEST_F(ViewerSessionTest, AModelOfAnotherActionSpaceIsRefused) {
  SessionOptions options = Seeded(1);
  options.request.overrides = {{"use_steering_commands", "true"}, {"fixed_step_size", "0.25"}};
  ViewerSession session(client_, options);
  EXPECT_THROW(session.SetModel(TinyPolicy(), "tiny.pt"), ViewerError);
}

TEST_F(ViewerSessionTest, TheTokenIsPassedOn) {
  auto options = testing::TestServerOptions();
  options.service.token = "viewer-token";
  auto secured = testing::StartServer(options);
  try {
    ViewerSession refused(testing::ClientFor(*secured), Seeded(1));
    ADD_FAILURE() << "a session without the token was created";
  } catch (const client::EnvClientError& error) {
    EXPECT_EQ(error.code(), client::RpcCode::kUnauthenticated);
  }
  ViewerSession session(testing::ClientFor(*secured, "viewer-token"), Seeded(1));
  EXPECT_EQ(session.StepPixel(48, 60).at("info").at("steps"), 1);
}

TEST_F(ViewerSessionTest, ServerErrorsComeBackWithTheirCodeAndTheSessionGoesOn) {
  ViewerSession session(client_, Seeded(2));
  try {
    session.Step(96 * 96);
    ADD_FAILURE() << "an action outside the map was taken";
  } catch (const client::EnvClientError& error) {
    EXPECT_EQ(error.code(), client::RpcCode::kInvalidArgument);
  }
  const auto state = session.State();
  EXPECT_EQ(state.at("error").at("code"), "INVALID_ARGUMENT");
  EXPECT_EQ(state.at("error").at("rpc"), "Step");
  EXPECT_THROW(session.StepPixel(96, 0), ViewerError);
  EXPECT_THROW(session.StepSteer(Steer::kLeft), ViewerError);
  EXPECT_EQ(session.StepPixel(10, 10).at("info").at("steps"), 1);
  EXPECT_TRUE(session.State().at("error").is_null());

  // The server forgets the instance (as after its idle timeout): reset makes a new one.
  const std::string old_id = session.State().at("env_id");
  client_->CloseEnv(old_id);
  try {
    session.StepPixel(10, 20);
    ADD_FAILURE() << "a step on a closed instance went through";
  } catch (const client::EnvClientError& error) {
    EXPECT_EQ(error.code(), client::RpcCode::kNotFound);
  }
  const auto reset = session.Reset(7);
  EXPECT_NE(reset.at("env_id"), old_id);
  EXPECT_EQ(reset.at("episode_seed"), 7);
  EXPECT_EQ(reset.at("episode"), 2);
  EXPECT_EQ(session.StepPixel(10, 20).at("info").at("steps"), 1);
}

TEST(SteeringAction, ArrowsPickTheNearestTurn) {
  EXPECT_EQ(SteeringAction(Steer::kLeft, 4), 0);
  EXPECT_EQ(SteeringAction(Steer::kForward, 4), 1);
  EXPECT_EQ(SteeringAction(Steer::kRight, 4), 2);
  EXPECT_EQ(SteeringAction(Steer::kBack, 4), 3);
  EXPECT_EQ(SteeringAction(Steer::kForward, 8), 2);
  EXPECT_EQ(SteeringAction(Steer::kBack, 8), 6);
}

TEST_F(ViewerSessionTest, SteeringEnvironmentsTakeArrowKeys) {
  SessionOptions options = Seeded(3);
  options.request.overrides = {{"use_steering_commands", "true"}, {"fixed_step_size", "0.25"}};
  ViewerSession session(client_, options);
  EXPECT_TRUE(session.State().at("steering").get<bool>());
  EXPECT_THROW(session.StepPixel(10, 10), ViewerError);
  const auto after = session.StepSteer(Steer::kForward);
  EXPECT_EQ(after.at("last_action").at("action"), 1);
  EXPECT_EQ(after.at("last_action").at("how"), "steer");
  EXPECT_FALSE(after.at("last_action").contains("pixel"));
}

}  // namespace
}  // namespace sam::viewer
