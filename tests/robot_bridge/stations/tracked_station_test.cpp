// A fake-world station in process on a simulated clock: Reset mirrors the table, Step drives the
// world's robot along the mirror's plan and scores it as the simulator does; a blocked robot is a
// collision; stale poses and explicit stops halt the wheels; cubes vanish, come back and are
// delivered once.
#include "robot_bridge/stations/tracked_station.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "robot_bridge/fake_world/fake_world.h"
#include "robot_bridge/stations/built_in_stations.h"
#include "robot_bridge/stations/mirror_table.h"
#include "server/sim/constants.h"
#include "server/sim/environment.h"
#include "tests/robot_bridge/stations/push_script.h"
#include "tests/robot_bridge/stations/small_empty_table.h"

namespace sam::bridge {
namespace {

using testing::ActionTowards;

class FakeStationTest : public ::testing::Test {
 protected:
  explicit FakeStationTest(StationTiming timing = {}) {
    StationConfig config;
    config.name = "test-table";
    config.room = "SmallEmpty";
    config.timing = timing;
    FakeWorldOptions options;
    options.frames_per_s = kFakeWorldFramesPerSecond;
    TrackedStationParts parts = FakeWorldStationParts(config, options, clock_);
    world_ = static_cast<FakeWorld*>(parts.hardware.get());
    station_ = std::make_unique<TrackedStation>(std::move(parts), clock_);
    mirror_ = std::make_unique<sim::Environment>(sim::PresetConfig("SmallEmpty"));
  }

  // The next table: the robot at `robot`, cubes (tags 5, 6, ...) at `cubes`, and `extra` obstacles.
  void SetTable(const sim::Pose2& robot, std::vector<sim::Pose2> cubes, std::vector<sim::Obstacle> extra = {}) {
    world_->SetNextTable(testing::SmallEmptyTable(robot, std::move(cubes), extra));
  }

  sim::Pose2 WorldRobot() const { return world_->world().Scene()->robot; }

  SimulatedClock clock_;
  FakeWorld* world_ = nullptr;  // owned by station_
  std::unique_ptr<TrackedStation> station_;
  std::unique_ptr<sim::Environment> mirror_;
  StopSignal stop_;
};

TEST_F(FakeStationTest, ResetMirrorsTheTrackedTableWithinMillimetres) {
  station_->Reset(*mirror_, stop_);
  const sim::SceneSnapshot truth = *world_->world().Scene();
  const sim::SceneSnapshot mirrored = *mirror_->Scene();
  EXPECT_LT(sim::Distance(mirrored.robot.position(), truth.robot.position()), 0.003);
  EXPECT_LT(std::abs(sim::HeadingDifference(mirrored.robot.heading_rad, truth.robot.heading_rad)), 0.02);
  ASSERT_EQ(mirrored.cubes.size(), truth.cubes.size());
  for (const auto& [tag_id, index] : station_->cube_index_by_tag()) {
    const sim::Vec2 true_position = truth.cubes[tag_id - kSyntheticFirstCubeTagId].pose.position();
    EXPECT_LT(sim::Distance(mirrored.cubes[index].pose.position(), true_position), 0.003) << "cube tag " << tag_id;
  }
  EXPECT_EQ(mirror_->observation().channels, mirror_->spec().channels);
}

TEST_F(FakeStationTest, StepDrivesTheRobotAlongTheMirrorsPlanAndScoresLikeTheSimulator) {
  SetTable({-0.25, 0.0, 0.3}, {{0.3, -0.15, 0.0}, {-0.3, 0.15, 0.5}});
  station_->Reset(*mirror_, stop_);
  const sim::Vec2 target{0.05, -0.05};
  const int action = ActionTowards(mirror_->config(), mirror_->Scene()->robot, target);
  const sim::ActionPlan plan = mirror_->PlanAction(action);
  double planned_m = 0.0;
  for (std::size_t k = 1; k < plan.waypoints_m.size(); ++k)
    planned_m += sim::Distance(plan.waypoints_m[k - 1], plan.waypoints_m[k]);

  const sim::StepResult result = station_->Step(*mirror_, action, stop_);
  // The world's robot went where the mirror planned, and the mirror follows the world.
  EXPECT_LT(sim::Distance(WorldRobot().position(), plan.waypoints_m.back()), 0.015);
  EXPECT_LT(sim::Distance(mirror_->Scene()->robot.position(), WorldRobot().position()), 0.003);
  const sim::StepInfo& info = result.info;
  EXPECT_EQ(info.steps, 1);
  EXPECT_FALSE(info.collision);
  EXPECT_FALSE(info.nonmovement);
  EXPECT_FALSE(info.done);
  EXPECT_NEAR(info.distance_m, planned_m, 0.03);
  EXPECT_DOUBLE_EQ(info.ministeps, info.distance_m / mirror_->config().ministep_size);
  EXPECT_EQ(info.cubes, 0);
  EXPECT_GT(info.physics_steps, 0);
  // No cube moved: no partial reward, no penalty.
  EXPECT_NEAR(info.reward, 0.0, 0.02);
  EXPECT_DOUBLE_EQ(info.cumulative_reward, info.reward);
  EXPECT_DOUBLE_EQ(info.cumulative_distance_m, info.distance_m);
  EXPECT_EQ(result.observation.data, mirror_->observation().data);

  // A second step adds up.
  const int back = ActionTowards(mirror_->config(), mirror_->Scene()->robot, {-0.2, 0.05});
  const sim::StepInfo second = station_->Step(*mirror_, back, stop_).info;
  EXPECT_EQ(second.steps, 2);
  EXPECT_EQ(second.inactivity, 2);
  EXPECT_DOUBLE_EQ(second.cumulative_distance_m, info.distance_m + second.distance_m);
  EXPECT_DOUBLE_EQ(second.cumulative_reward, info.reward + second.reward);
}

TEST_F(FakeStationTest, ARobotBlockedByWhatTheMirrorDoesNotKnowIsACollision) {
  // A box on the table that is not in the mirror's room, just ahead of the robot.
  sim::Obstacle box{sim::ObstacleKind::kColumn, {0.0, 0.0, 0.0}, 0.1, 0.3};
  SetTable({-0.2, 0.0, 0.0}, {{0.3, -0.15, 0.0}}, {box});
  station_->Reset(*mirror_, stop_);
  const int action = ActionTowards(mirror_->config(), mirror_->Scene()->robot, {0.25, 0.0});
  const sim::StepInfo info = station_->Step(*mirror_, action, stop_).info;
  EXPECT_TRUE(info.collision);
  EXPECT_LT(WorldRobot().x_m, -0.05 - sim::kRobotFrontEdge_m + 0.01);  // stopped at the box
  EXPECT_LE(info.reward, -mirror_->config().collision_penalty + 0.02);
}

TEST_F(FakeStationTest, StalePosesStopTheWheelsUntilTheRobotIsSeenAgain) {
  SetTable({-0.3, 0.0, 0.0}, {{0.3, -0.15, 0.0}});
  station_->Reset(*mirror_, stop_);
  const double start_s = clock_.now_s();
  double hidden_at_s = -1, stopped_at_s = -1;
  sim::Pose2 stopped_pose;
  double moved_while_stopped_m = 0.0;
  world_->SetBeforeEachFrame([&](FakeWorld& world, double now_s) {
    if (hidden_at_s < 0 && now_s - start_s > 0.8) {
      world.SetRobotHidden(true);
      hidden_at_s = now_s;
    }
    if (hidden_at_s >= 0 && stopped_at_s < 0 && world.robot().stopped()) {
      stopped_at_s = now_s;
      stopped_pose = world.world().Scene()->robot;
    }
    // Latency and deceleration let it roll on a little; after that it stands.
    if (stopped_at_s >= 0 && now_s - stopped_at_s > 0.3 && now_s - hidden_at_s < 2.0) {
      moved_while_stopped_m = std::max(moved_while_stopped_m,
                                       sim::Distance(world.world().Scene()->robot.position(), stopped_pose.position()));
    }
    if (hidden_at_s >= 0 && now_s - hidden_at_s > 2.0) world.SetRobotHidden(false);
  });
  const int action = ActionTowards(mirror_->config(), mirror_->Scene()->robot, {0.3, 0.0});
  const sim::StepInfo info = station_->Step(*mirror_, action, stop_).info;
  ASSERT_GE(stopped_at_s, 0) << "the wheels never stopped";
  // The last pose was seen one frame before the hand came, and the wheels stopped at a frame
  // whose pose was at most 0.5 s old; this hook sees that one frame after.
  const double frame_s = 1.0 / kFakeWorldFramesPerSecond;
  EXPECT_LE((stopped_at_s - frame_s) - (hidden_at_s - frame_s), 0.5 + 1e-9);
  EXPECT_LT(moved_while_stopped_m, 0.03);
  // Seen again, it drove on and arrived.
  EXPECT_FALSE(info.collision);
  EXPECT_GT(WorldRobot().x_m, 0.1);
}

TEST_F(FakeStationTest, AStopDuringAStepHaltsTheRobotAndEndsTheEpisode) {
  SetTable({-0.3, 0.0, 0.0}, {{0.3, -0.15, 0.0}});
  station_->Reset(*mirror_, stop_);
  const double start_s = clock_.now_s();
  double stopped_at_s = -1;
  world_->SetBeforeEachFrame([&](FakeWorld&, double now_s) {
    if (stopped_at_s < 0 && now_s - start_s > 1.0) {
      stopped_at_s = now_s;
      station_->StopRobot("CloseEnv");  // what the station pool does, before raising the signal
    }
  });
  const int action = ActionTowards(mirror_->config(), mirror_->Scene()->robot, {0.3, 0.0});
  EXPECT_THROW(station_->Step(*mirror_, action, stop_), sim::StepAbandonedError);
  EXPECT_TRUE(world_->robot().stopped());
  EXPECT_LT(clock_.now_s() - stopped_at_s, 0.15);  // within the frame after it
  EXPECT_THROW(station_->Step(*mirror_, action, stop_), sim::EpisodeStateError);
}

TEST_F(FakeStationTest, ACubePushedIntoTheReceptacleIsDeliveredOnce) {
  // The receptacle is at (0.425, 0.175); a cube between it and the robot.
  SetTable({0.1, 0.175, 0.0}, {{0.24, 0.175, 0.0}, {-0.3, -0.15, 0.0}});
  station_->Reset(*mirror_, stop_);
  const int push = ActionTowards(mirror_->config(), mirror_->Scene()->robot, {0.44, 0.175});
  const sim::StepInfo info = station_->Step(*mirror_, push, stop_).info;
  EXPECT_EQ(info.cubes, 1);
  EXPECT_GT(info.reward, 1.0);  // delivered, and pushed nearer first
  EXPECT_EQ(info.inactivity, 0);
  EXPECT_FALSE(info.done);
  EXPECT_TRUE(world_->world().Scene()->cubes[0].removed);
  EXPECT_TRUE(mirror_->Scene()->cubes[station_->cube_index_by_tag().at(kSyntheticFirstCubeTagId)].removed);
  // The next step delivers nothing more.
  const int away = ActionTowards(mirror_->config(), mirror_->Scene()->robot, {0.0, 0.0});
  const sim::StepInfo next = station_->Step(*mirror_, away, stop_).info;
  EXPECT_EQ(next.cubes, 0);
  EXPECT_EQ(next.cumulative_cubes, 1);
}

TEST_F(FakeStationTest, TheLastCubeDeliveredEndsTheEpisode) {
  SetTable({0.1, 0.175, 0.0}, {{0.24, 0.175, 0.0}});
  station_->Reset(*mirror_, stop_);
  const int push = ActionTowards(mirror_->config(), mirror_->Scene()->robot, {0.44, 0.175});
  const sim::StepInfo info = station_->Step(*mirror_, push, stop_).info;
  EXPECT_EQ(info.cubes, 1);
  EXPECT_TRUE(info.done);
  EXPECT_FALSE(info.truncated);
  EXPECT_THROW(station_->Step(*mirror_, push, stop_), sim::EpisodeStateError);
}

TEST_F(FakeStationTest, ACubeHiddenBrieflyStaysACubeGoneIsRemovedAndOneBackIsMirroredAgain) {
  SetTable({-0.3, 0.0, 0.0}, {{0.3, -0.15, 0.0}, {0.2, 0.15, 0.0}});
  station_->Reset(*mirror_, stop_);
  const int first = kSyntheticFirstCubeTagId, second = kSyntheticFirstCubeTagId + 1;
  const int index_first = station_->cube_index_by_tag().at(first);
  const int index_second = station_->cube_index_by_tag().at(second);

  // A hand over the first cube for two frames mid-step, over the second from then on.
  const double start_s = clock_.now_s();
  world_->SetBeforeEachFrame([&](FakeWorld& world, double now_s) {
    const double t = now_s - start_s;
    world.SetCubeHidden(first, t > 0.5 && t < 0.7);
    if (t > 0.5) world.SetCubeHidden(second, true);
  });
  int action = ActionTowards(mirror_->config(), mirror_->Scene()->robot, {-0.15, 0.0});
  sim::StepInfo info = station_->Step(*mirror_, action, stop_).info;
  EXPECT_FALSE(mirror_->Scene()->cubes[index_first].removed);
  EXPECT_TRUE(mirror_->Scene()->cubes[index_second].removed);
  EXPECT_EQ(info.cubes_out_of_play, 1);
  EXPECT_FALSE(info.done);

  // The hand goes away: the second cube is mirrored again where it stands.
  world_->SetBeforeEachFrame({});
  world_->SetCubeHidden(second, false);
  action = ActionTowards(mirror_->config(), mirror_->Scene()->robot, {-0.3, 0.0});
  info = station_->Step(*mirror_, action, stop_).info;
  EXPECT_FALSE(mirror_->Scene()->cubes[index_second].removed);
  EXPECT_LT(sim::Distance(mirror_->Scene()->cubes[index_second].pose.position(), {0.2, 0.15}), 0.003);
  EXPECT_EQ(info.cubes_out_of_play, 0);
}

class FakeStationResetTest : public FakeStationTest {
 protected:
  FakeStationResetTest() : FakeStationTest(StationTiming{.reset_timeout_s = 1.0}) {}
};

TEST_F(FakeStationResetTest, ResetSaysWhatIsMissingWhenTheTableIsNotSetInTime) {
  world_->SetRobotHidden(true);
  try {
    station_->Reset(*mirror_, stop_);
    FAIL() << "Reset without a robot returned";
  } catch (const sim::EpisodeStateError& error) {
    EXPECT_NE(std::string(error.what()).find("its tag 4 is unseen"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("reset_timeout_s"), std::string::npos) << error.what();
  }
  world_->SetRobotHidden(false);
  for (int tag = kSyntheticFirstCubeTagId; tag < kSyntheticFirstCubeTagId + 10; ++tag) world_->SetCubeHidden(tag, true);
  try {
    station_->Reset(*mirror_, stop_);
    FAIL() << "Reset without cubes returned";
  } catch (const sim::EpisodeStateError& error) {
    EXPECT_NE(std::string(error.what()).find("no cubes"), std::string::npos) << error.what();
  }
  for (int tag = kSyntheticFirstCubeTagId; tag < kSyntheticFirstCubeTagId + 10; ++tag)
    world_->SetCubeHidden(tag, false);
  station_->Reset(*mirror_, stop_);
}

TEST_F(FakeStationTest, ARaisedStopEndsAResetAtOnce) {
  stop_.Raise("SIGTERM");
  EXPECT_THROW(station_->Reset(*mirror_, stop_), sim::StepAbandonedError);
}

}  // namespace
}  // namespace sam::bridge
