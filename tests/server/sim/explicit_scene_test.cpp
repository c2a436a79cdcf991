#include "server/sim/explicit_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "server/sim/constants.h"
#include "server/sim/environment.h"
#include "tests/server/sim/scenes.h"

namespace sam::sim {
namespace {

ExplicitScene SceneOf(const RoomLayout& layout) {
  return ExplicitScene{layout.room_length_m, layout.room_width_m, layout.obstacles, layout.robot_start,
                       layout.cube_starts};
}

TEST(ExplicitScene, JsonRoundTripKeepsEveryObstacleAndPose) {
  const RoomLayout layout =
      testing::EmptyRoom(Pose2{0.1, -0.1, 0.5}, {Pose2{0.2, 0.1, 0.3}}, {testing::Column(-0.2, 0.0)});
  const ExplicitScene scene = ParseExplicitScene(ExplicitSceneToJson(SceneOf(layout)));
  ASSERT_EQ(scene.obstacles.size(), layout.obstacles.size());
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    EXPECT_EQ(scene.obstacles[i].pose, layout.obstacles[i].pose);
    EXPECT_EQ(scene.obstacles[i].kind == ObstacleKind::kCornerFillet,
              layout.obstacles[i].kind == ObstacleKind::kCornerFillet);
  }
  EXPECT_EQ(scene.robot, layout.robot_start);
  ASSERT_EQ(scene.cubes.size(), 1u);
  EXPECT_EQ(scene.cubes[0], layout.cube_starts[0]);
}

TEST(ExplicitScene, BadScenesNameTheFieldAndWhatIsAllowed) {
  auto message_of = [](const std::string& text) {
    try {
      ParseExplicitScene(text);
    } catch (const ConfigError& error) {
      return std::string(error.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message_of("[1, 2").find("is not JSON"), std::string::npos);
  const std::string room = R"("room_length_m": 1, "room_width_m": 0.5, )";
  EXPECT_NE(message_of("{" + room + R"("obstacles": [], "cubes": []})").find("robot: missing"), std::string::npos);
  EXPECT_NE(message_of("{" + room + R"("obstacles": [{"kind": "cone", "x_m": 0, "y_m": 0, "heading_rad": 0}],
              "robot": {"x_m": 0, "y_m": 0, "heading_rad": 0}, "cubes": []})")
                .find(R"(is not a kind; use "box" or "corner")"),
            std::string::npos);
  EXPECT_NE(message_of("{" + room +
                       R"("obstacles": [], "robot": {"x_m": "a", "y_m": 0, "heading_rad": 0}, "cubes": []})")
                .find("robot.x_m: must be a number"),
            std::string::npos);
  EXPECT_NE(message_of(R"({"room_length_m": 30, "room_width_m": 0.5, "obstacles": [], "cubes": [],
              "robot": {"x_m": 0, "y_m": 0, "heading_rad": 0}})")
                .find("room_length_m: 30 is outside (0, 20]"),
            std::string::npos);
}

TEST(ExplicitScene, AnEnvironmentStartsInTheSceneWithoutSettling) {
  const EnvConfig config = PresetConfig("SmallEmpty");
  ExplicitScene scene =
      SceneOf(testing::EmptyRoom(Pose2{-0.2, 0.05, 1.0}, {Pose2{0.1, 0.1, 0.2}, Pose2{0.0, -0.15, 0.0}}));
  Environment env(config);
  env.ResetToScene(scene);
  const SceneSnapshot snapshot = *env.Scene();
  EXPECT_NEAR(snapshot.robot.x_m, -0.2, 1e-9);
  EXPECT_NEAR(snapshot.robot.heading_rad, 1.0, 1e-9);
  ASSERT_EQ(snapshot.cubes.size(), 2u);
  EXPECT_NEAR(snapshot.cubes[1].pose.y_m, -0.15, 1e-9);
  EXPECT_TRUE(env.episode_active());
  env.Step(48 * 96 + 60);  // a step plays as in any episode

  scene.room_width_m = 0.6;
  EXPECT_THROW(env.ResetToScene(scene), ConfigError) << "the room must be the config's";
  scene.room_width_m = 0.5;
  scene.robot.x_m = 0.7;
  EXPECT_THROW(env.ResetToScene(scene), ConfigError) << "the robot must be inside the room";
}

TEST(Environment, DriveRobotWithVelocityMovesUnderPhysicsAndIsStoppedByWalls) {
  Environment env(PresetConfig("SmallEmpty"));
  env.ResetToScene(SceneOf(testing::EmptyRoom(Pose2{0.0, 0.0, 0.0}, {})));
  env.DriveRobotWithVelocity(0.1, 0.0, 1.0);
  EXPECT_NEAR(env.Scene()->robot.x_m, 0.1, 0.005) << "0.1 m/s for 1 s";
  env.DriveRobotWithVelocity(0.0, 1.0, 0.5);
  EXPECT_NEAR(env.Scene()->robot.heading_rad, 0.5, 0.02) << "1 rad/s for 0.5 s";
  env.DriveRobotWithVelocity(0.0, -0.5, 1.0);
  env.DriveRobotWithVelocity(0.2, 0.0, 5.0);  // 1 m towards the wall at x = 0.5
  EXPECT_LT(env.Scene()->robot.x_m + kRobotFrontEdge_m, 0.5 + 0.003) << "the wall stops the robot";
  EXPECT_THROW(env.DriveRobotWithVelocity(0.1, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(env.DriveRobotWithVelocity(NAN, 0.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace sam::sim
