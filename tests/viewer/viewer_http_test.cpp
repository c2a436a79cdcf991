// sam_viewer's HTTP API on a loopback port, against a real in-process sam_env_server.
#include <gtest/gtest.h>
#include <httplib.h>

#include <thread>

#include "tests/server/test_server.h"
#include "viewer/viewer_http.h"

namespace sam::viewer {
namespace {

class ViewerHttpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SessionOptions options;
    options.seed = 4;
    session_ = std::make_unique<ViewerSession>(testing::ClientFor(*server_), options);
    http_ = std::make_unique<ViewerHttpServer>(*session_, "127.0.0.1", 0);
    serving_ = std::thread([this] { http_->Serve(); });
    web_ = std::make_unique<httplib::Client>("127.0.0.1", http_->port());
    // Serve() may not have started listening yet: wait for the first answer.
    for (int k = 0; k < 200 && !web_->Get("/api/state"); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  void TearDown() override {
    http_->Stop();
    serving_.join();
  }

  nlohmann::json Post(const std::string& path, const nlohmann::json& body, int expected_status) {
    auto response = web_->Post(path, body.dump(), "application/json");
    EXPECT_TRUE(response) << path;
    if (!response) return nullptr;
    EXPECT_EQ(response->status, expected_status) << path << " " << response->body;
    return nlohmann::json::parse(response->body);
  }

  std::unique_ptr<service::EnvServer> server_ = testing::StartServer();
  std::unique_ptr<ViewerSession> session_;
  std::unique_ptr<ViewerHttpServer> http_;
  std::thread serving_;
  std::unique_ptr<httplib::Client> web_;
};

TEST_F(ViewerHttpTest, ThePageStateAndPictures) {
  auto page = web_->Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<title>sam_viewer</title>"), std::string::npos);

  auto state = web_->Get("/api/state");
  ASSERT_TRUE(state);
  const auto json = nlohmann::json::parse(state->body);
  EXPECT_EQ(json.at("spec").at("channels"), 4);
  EXPECT_EQ(json.at("steering"), false);
  EXPECT_TRUE(json.at("model").is_null());
  EXPECT_EQ(json.at("episode_seed"), 4);

  for (const std::string path : {"/api/channel/0.png", "/api/channel/3.png", "/api/scene.png"}) {
    auto png = web_->Get(path);
    ASSERT_TRUE(png) << path;
    EXPECT_EQ(png->status, 200) << path;
    EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
    EXPECT_EQ(png->body.substr(1, 3), "PNG") << path;
  }
  for (const std::string path : {"/api/channel/4.png", "/api/qmap.png", "/api/camera.png"}) {
    auto missing = web_->Get(path);
    ASSERT_TRUE(missing) << path;
    EXPECT_EQ(missing->status, 404) << path;
    EXPECT_TRUE(nlohmann::json::parse(missing->body).at("error").contains("code")) << path;
  }
}

TEST_F(ViewerHttpTest, StepByPixelActionAndReset) {
  const auto clicked = Post("/api/step", {{"pixel", {30, 40}}}, 200);
  EXPECT_EQ(clicked.at("last_action").at("action"), 30 * 96 + 40);
  EXPECT_EQ(clicked.at("info").at("steps"), 1);
  const auto numbered = Post("/api/step", {{"action", 5000}}, 200);
  EXPECT_EQ(numbered.at("last_action").at("action"), 5000);
  EXPECT_EQ(numbered.at("totals").at("steps"), 2);
  // The instance on the server took both steps.
  auto scene = testing::ClientFor(*server_)->GetScene(numbered.at("env_id").get<std::string>());
  EXPECT_DOUBLE_EQ(scene.robot.x_m, numbered.at("robot").at("x_m").get<double>());

  const auto reset = Post("/api/reset", {{"seed", 9}}, 200);
  EXPECT_EQ(reset.at("episode_seed"), 9);
  EXPECT_EQ(reset.at("totals").at("steps"), 0);
  EXPECT_TRUE(reset.at("info").is_null());
}

TEST_F(ViewerHttpTest, ErrorsAreJsonWithTheGrpcCodeAndTheViewerGoesOn) {
  const auto bad_action = Post("/api/step", {{"action", -1}}, 502);
  EXPECT_EQ(bad_action.at("error").at("code"), "INVALID_ARGUMENT");
  EXPECT_EQ(bad_action.at("error").at("rpc"), "Step");
  EXPECT_FALSE(bad_action.at("error").at("message").get<std::string>().empty());
  EXPECT_EQ(Post("/api/step", {{"pixel", {0, 96}}}, 400).at("error").at("code"), "INVALID_ARGUMENT");
  EXPECT_EQ(Post("/api/step", {{"greedy", true}}, 409).at("error").at("code"), "FAILED_PRECONDITION");
  EXPECT_EQ(Post("/api/run", {{"on", true}}, 409).at("error").at("code"), "FAILED_PRECONDITION");
  EXPECT_EQ(Post("/api/step", {{"steer", "left"}}, 409).at("error").at("code"), "FAILED_PRECONDITION");
  EXPECT_EQ(Post("/api/step", nlohmann::json::object(), 400).at("error").at("code"), "INVALID_ARGUMENT");
  // Not JSON, or not sent as JSON (what another web page could post here): refused.
  auto text = web_->Post("/api/step", R"({"action": 1})", "text/plain");
  ASSERT_TRUE(text);
  EXPECT_EQ(text->status, 400);
  auto garbage = web_->Post("/api/step", "{not json", "application/json");
  ASSERT_TRUE(garbage);
  EXPECT_EQ(garbage->status, 400);
  EXPECT_EQ(Post("/api/step", {{"pixel", {1, 2}}}, 200).at("info").at("steps"), 1);
}

}  // namespace
}  // namespace sam::viewer
