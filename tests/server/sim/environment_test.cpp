#include "server/sim/environment.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include "server/sim/constants.h"
#include "server/sim/explicit_scene.h"
#include "tests/server/sim/scenes.h"

namespace sam::sim {
namespace {

constexpr int kAhead = 24 * 96 + 48;  // 0.25 m straight ahead

int PixelAction(double forward_m, double right_m) {
  const int row = static_cast<int>(std::lround(48 - forward_m * 96));
  const int col = static_cast<int>(std::lround(48 + right_m * 96));
  return row * 96 + col;
}

// Resets SmallEmpty and arranges the robot and cubes by hand (the others removed).
void Arrange(Environment& env, const Pose2& robot, const std::vector<Pose2>& cubes) {
  env.Reset(0);
  env.SetRobotPose(robot);
  for (int c = 0; c < env.num_cubes(); ++c) {
    if (c < static_cast<int>(cubes.size())) {
      env.SetCubePose(c, cubes[c]);
    } else {
      env.RemoveCube(c);
    }
  }
  env.UpdateMapsFromCurrentPoses();
}

TEST(Environment, SpecAndObservationShape) {
  Environment env(PresetConfig("SmallColumns"));
  EXPECT_EQ(env.spec().channels, 4);
  EXPECT_EQ(env.spec().num_actions, 96 * 96);
  EXPECT_EQ(env.spec().channel_names, (std::vector<std::string>{"overhead_map", "robot", "shortest_path_from_robot",
                                                                "shortest_path_to_receptacle"}));
  const Observation& observation = env.Reset(3);
  EXPECT_EQ(observation.channels, 4);
  EXPECT_EQ(observation.data.size(), 4u * 96 * 96);
  // Robot channel: a disk of diameter 12 px at the centre.
  int robot_pixels = 0;
  for (int i = 0; i < 96; ++i) {
    for (int j = 0; j < 96; ++j) robot_pixels += observation.at(1, i, j) == 1.0f ? 1 : 0;
  }
  EXPECT_NEAR(robot_pixels, std::numbers::pi * 36, 12);
  EXPECT_EQ(observation.at(1, 48, 48), 1.0f);
  EXPECT_EQ(observation.at(1, 30, 48), 0.0f);
  // Distance channels: min 0, and the robot's own pixel is 0 distance from the robot.
  float minimum = 1e9f;
  for (int i = 0; i < 96; ++i) {
    for (int j = 0; j < 96; ++j) minimum = std::min(minimum, observation.at(3, i, j));
  }
  EXPECT_EQ(minimum, 0.0f);
  EXPECT_LT(observation.at(2, 48, 48), 0.02f);

  EnvConfig steering = PresetConfig("SmallEmpty");
  steering.use_steering_commands = true;
  steering.steering_commands_num_turns = 18;
  steering.fixed_step_size = 0.25;
  steering.use_position_channel = true;
  Environment steering_env(steering);
  EXPECT_EQ(steering_env.spec().channels, 6);
  EXPECT_EQ(steering_env.spec().num_actions, 18);
  EXPECT_EQ(steering_env.spec().action_kind, ActionKind::kSteeringCommands);
  const Observation& six = steering_env.Reset(0);
  EXPECT_FLOAT_EQ(six.at(4, 0, 95), static_cast<float>((95 - 48) / 96.0 * 0.25));
  EXPECT_FLOAT_EQ(six.at(5, 0, 95), static_cast<float>(0.5 * 0.25));
}

TEST(Environment, DistanceChannelsAreMetresOverTheDiagonalTimesTheScale) {
  EnvConfig config = PresetConfig("SmallEmpty");
  Environment env(config);
  Arrange(env, Pose2{-0.2, 0.01, 0.0}, {Pose2{0.4, -0.2, 0.0}});
  const Observation& observation = env.observation();
  // Straight ahead along a grid row: 24 px = 0.25 m from the robot.
  const float per_metre = static_cast<float>(0.25 / std::sqrt(2.0));
  EXPECT_NEAR(observation.at(2, 24, 48) - observation.at(2, 48, 48), 0.25f * per_metre, 1.1f / 96 * per_metre);
  EXPECT_EQ(observation.at(2, 48, 0), 0.0f) << "outside the room is unreachable and reads 0";

  EnvConfig euclidean = PresetConfig("SmallEmpty");
  euclidean.use_shortest_path_to_receptacle_channel = false;
  euclidean.use_distance_to_receptacle_channel = true;
  euclidean.use_shortest_path_channel = false;
  Environment euclidean_env(euclidean);
  EXPECT_EQ(euclidean_env.spec().channel_names,
            (std::vector<std::string>{"overhead_map", "robot", "distance_to_receptacle"}));
  Arrange(euclidean_env, Pose2{-0.2, 0.175, 0.0}, {Pose2{0.4, -0.2, 0.0}});
  const Observation& e = euclidean_env.observation();
  // Facing +x on the receptacle's row: 0.25 m ahead is 0.25 m closer to it.
  EXPECT_NEAR(e.at(2, 48, 48) - e.at(2, 24, 48), 0.25f * per_metre, 1.1f / 96 * per_metre);
  float minimum = 1e9f;
  for (float v : std::vector<float>(e.data.begin() + 2 * 96 * 96, e.data.end())) minimum = std::min(minimum, v);
  EXPECT_EQ(minimum, 0.0f);
}

TEST(Environment, CubeAtAKnownOffsetAppearsAtTheExpectedCropPixel) {
  Environment env(PresetConfig("SmallEmpty"));
  const double forward_m = 0.2, right_m = 0.05;
  for (double heading_deg : {0.0, 37.0, 90.0, 180.0, -135.0}) {
    SCOPED_TRACE("heading " + std::to_string(heading_deg));
    const double h = DegreesToRadians(heading_deg);
    const Pose2 robot{0.0, 0.0, h};
    const Pose2 cube{forward_m * std::cos(h) + right_m * std::sin(h), forward_m * std::sin(h) - right_m * std::cos(h),
                     h};
    Arrange(env, robot, {cube});
    const Observation& observation = env.observation();
    // The crop pixel whose action targets the cube's centre shows the cube (class 4 / 8).
    const int row = 48 - static_cast<int>(std::lround(forward_m * 96)),
              col = 48 + static_cast<int>(std::lround(right_m * 96));
    EXPECT_EQ(observation.at(0, row, col), 0.5f);
    EXPECT_EQ(observation.at(0, row + 1, col - 1), 0.5f);
    // 6 cm to the side of the cube is floor.
    EXPECT_EQ(observation.at(0, row, col - 10), 0.125f);
    EXPECT_EQ(observation.at(0, row, col + 8), 0.125f);
  }
}

TEST(Environment, DeliveringACubeGivesPlusOneAndRemovesIt) {
  Environment env(PresetConfig("SmallEmpty"));
  Arrange(env, Pose2{0.15, 0.175, 0.0}, {Pose2{0.25, 0.175, 0.0}});
  const StepResult result = env.Step(PixelAction(0.3, 0.0));
  EXPECT_EQ(result.info.cubes, 1);
  EXPECT_EQ(result.info.cumulative_cubes, 1);
  EXPECT_GT(result.info.reward, 1.0) << "+1, and the push towards the receptacle earned partial reward";
  EXPECT_TRUE(result.info.done) << "the last cube was delivered";
  EXPECT_FALSE(result.info.truncated);
  EXPECT_TRUE(env.Scene()->cubes[0].removed);
  EXPECT_EQ(result.observation.data.size(), 4u * 96 * 96) << "the final observation is returned";
  EXPECT_THROW(env.Step(0), EpisodeStateError);
}

class PartialRewards : public ::testing::TestWithParam<bool> {};

TEST_P(PartialRewards, TowardsTheReceptacleIsPositiveAndAwayNegative) {
  EnvConfig config = PresetConfig("SmallEmpty");
  config.use_shortest_path_partial_rewards = GetParam();
  Environment env(config);
  Arrange(env, Pose2{-0.25, 0.0, 0.0}, {Pose2{-0.15, 0.0, 0.0}, Pose2{-0.4, -0.2, 0.0}});
  const StepResult towards = env.Step(PixelAction(0.25, 0.0));
  EXPECT_FALSE(towards.info.collision);
  EXPECT_GT(towards.info.reward, 0.2);
  EXPECT_NEAR(towards.info.distance_m, 0.25 - kRobotRadius_m, 0.01);
  EXPECT_NEAR(towards.info.ministeps, towards.info.distance_m / 0.25, 1e-12);  // no segment cut short

  Arrange(env, Pose2{0.25, 0.0, std::numbers::pi}, {Pose2{0.15, 0.0, 0.0}, Pose2{-0.4, -0.2, 0.0}});
  const StepResult away = env.Step(PixelAction(0.25, 0.0));
  EXPECT_FALSE(away.info.collision);
  EXPECT_LT(away.info.reward, -0.2);
}

// A mirror scores a real step from the distances before and after, both measured over the
// step's start (before UpdateMapsFromCurrentPoses): the same reward as the simulator's step.
TEST_P(PartialRewards, AMirrorMeasuringBothEndsGetsTheStepsPartialReward) {
  EnvConfig config = PresetConfig("SmallEmpty");
  config.use_shortest_path_partial_rewards = GetParam();
  Environment simulated(config), mirror(config);
  const Pose2 robot{-0.25, 0.0, 0.0};
  const std::vector<Pose2> cubes{Pose2{-0.15, 0.0, 0.0}};
  Arrange(simulated, robot, cubes);
  Arrange(mirror, robot, cubes);
  const double before_m = mirror.PartialRewardDistance_m(0);
  // In the open room the shortest path is the straight line, as the authors measure it.
  EXPECT_NEAR(before_m, Distance({-0.15, 0.0}, mirror.Scene()->receptacle_center_m), 1e-12);
  const StepInfo info = simulated.Step(PixelAction(0.25, 0.0)).info;
  ASSERT_FALSE(info.collision || info.nonmovement || info.cubes > 0);
  mirror.SetRobotPose(simulated.Scene()->robot);
  mirror.SetCubePose(0, simulated.Scene()->cubes[0].pose);
  const double after_m = mirror.PartialRewardDistance_m(0);
  EXPECT_NEAR(info.reward, config.partial_rewards_scale * (before_m - after_m), 1e-9);
  EXPECT_THROW(mirror.PartialRewardDistance_m(mirror.num_cubes()), EpisodeStateError);
}

INSTANTIATE_TEST_SUITE_P(ShortestPathAndEuclidean, PartialRewards, ::testing::Bool());

TEST(Environment, NoPartialRewardsMode) {
  EnvConfig config = PresetConfig("SmallEmpty");
  config.partial_rewards_scale = 0;
  Environment env(config);
  Arrange(env, Pose2{-0.25, 0.0, 0.0}, {Pose2{-0.15, 0.0, 0.0}});
  EXPECT_EQ(env.Step(PixelAction(0.25, 0.0)).info.reward, 0.0);
}

TEST(Environment, CollisionAndNonmovementPenalties) {
  Environment env(PresetConfig("SmallEmpty"));
  // Heading diagonally at the bottom wall: the blade target is clamped to the wall, and the
  // front corner of the robot's box meets the wall before the blade's centre gets there.
  Arrange(env, Pose2{0.0, -0.1, -std::numbers::pi / 4}, {Pose2{-0.4, 0.2, 0.0}});
  const StepResult into_wall = env.Step(PixelAction(0.45, 0.0));
  EXPECT_TRUE(into_wall.info.collision);
  EXPECT_GT(into_wall.info.distance_m, 0.05) << "the path before the collision counts as driven";
  // As in the authors' environment, the collision cut the only segment short, so the step also
  // counts as not moving (no segment completed, no turn): both penalties.
  EXPECT_TRUE(into_wall.info.nonmovement);
  // The far cube settles by micrometres, and its partial-reward distance is exact (the authors'),
  // not a pixel's: a partial reward of the order of 1e-6 comes with the penalties.
  EXPECT_NEAR(into_wall.info.reward, -0.5, 1e-4);
  // A target where the blade already is: the robot neither moves 5 mm nor turns 1 degree.
  Arrange(env, Pose2{0.0, 0.0, 0.0}, {Pose2{-0.4, 0.2, 0.0}});
  const StepResult idle = env.Step(PixelAction(kRobotRadius_m, 0.0));
  EXPECT_TRUE(idle.info.nonmovement);
  EXPECT_FALSE(idle.info.collision);
  EXPECT_NEAR(idle.info.reward, -0.25, 1e-4);
}

TEST(Environment, ARobotThatStopsAtItsWaypointInTheStepItTouchesAWallIsCreditedTheSegment) {
  // One of the authors' scenes (SmallEmpty, seed 0, its first action, the cubes left out): the robot
  // drives 0.145 m towards the top wall and comes to rest at its waypoint in the physics step its
  // contact with the wall begins. Their loop flags the collision and still runs that step's
  // waypoint check, which credits the segment: their ministeps are 0.581.
  Environment env(PresetConfig("SmallEmpty"));
  const RoomLayout room = testing::EmptyRoom(Pose2{0.04256826088650125, 0.08006325395567622, 0.6456813153095001}, {});
  env.ResetToScene(ExplicitScene{room.room_length_m, room.room_width_m, room.obstacles, room.robot_start, {}});
  const StepInfo& info = env.Step(2732).info;
  EXPECT_TRUE(info.collision);
  EXPECT_NEAR(info.ministeps, 0.581, 0.001);
  EXPECT_NEAR(info.ministeps * env.config().ministep_size, info.distance_m, 1e-12) << "the whole path, credited";
  EXPECT_FALSE(info.nonmovement);
  EXPECT_NEAR(info.reward, -env.config().collision_penalty, 1e-12);
}

TEST(Environment, HundredIdleStepsEndTheEpisode) {
  Environment env(PresetConfig("SmallEmpty"));
  Arrange(env, Pose2{0.0, 0.0, 0.0}, {Pose2{-0.42, -0.2, 0.0}});
  const int forward = PixelAction(0.15, 0.0), back = PixelAction(-0.15, 0.0);
  for (int step = 1; step <= 100; ++step) {
    const StepResult result = env.Step(step % 2 ? forward : back);
    ASSERT_EQ(result.info.cubes, 0);
    EXPECT_EQ(result.info.inactivity, step);
    EXPECT_EQ(result.info.steps, step);
    if (step < 100) {
      ASSERT_FALSE(result.info.done) << step;
    } else {
      EXPECT_TRUE(result.info.done);
      EXPECT_TRUE(result.info.truncated);
    }
  }
  EXPECT_FALSE(env.episode_active());
}

TEST(Environment, BadCallsThrowAndLeaveItUsable) {
  Environment env(PresetConfig("SmallEmpty"));
  EXPECT_THROW(env.Step(0), EpisodeStateError);
  env.Reset(1);
  try {
    env.Step(96 * 96);
    FAIL();
  } catch (const InvalidActionError& error) {
    EXPECT_NE(std::string(error.what()).find("9216"), std::string::npos);
  }
  EXPECT_THROW(env.Step(-1), InvalidActionError);
  EXPECT_THROW(env.SetCubePose(10, Pose2{}), EpisodeStateError);
  EXPECT_NO_THROW(env.Step(kAhead));
}

TEST(Environment, ARaisedAbandonFlagStopsAStepBetweenPhysicsStepsAndEndsTheEpisode) {
  std::atomic<bool> abandon{false};
  Environment env(PresetConfig("SmallEmpty"));
  env.SetAbandonFlag(&abandon);
  env.Reset(5);
  EXPECT_EQ(env.Step(4000).info.steps, 1);
  abandon = true;
  EXPECT_THROW(env.Step(4000), StepAbandonedError);
  EXPECT_FALSE(env.episode_active());
  EXPECT_THROW(env.Step(4000), EpisodeStateError) << "an abandoned episode must be Reset";
  EXPECT_THROW(env.Reset(5), StepAbandonedError) << "Reset settles with physics steps too";
  abandon = false;
  env.Reset(5);
  EXPECT_EQ(env.Step(4000).info.steps, 1);

  // Raised from another thread while a step runs.
  std::thread raiser([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    abandon = true;
  });
  bool abandoned = false;
  for (int i = 0; i < 2000 && !abandoned; ++i) {
    try {
      if (env.Step(i % 2 == 0 ? 0 : 9215).info.done) env.Reset();
    } catch (const StepAbandonedError&) {
      abandoned = true;
    } catch (const EpisodeStateError&) {
      abandoned = true;  // the flag came up during a Reset
    }
  }
  raiser.join();
  EXPECT_TRUE(abandoned);
}

TEST(Environment, PlanActionMovesNothing) {
  Environment env(PresetConfig("SmallEmpty"));
  Arrange(env, Pose2{-0.2, 0.0, 0.0}, {Pose2{0.3, 0.2, 0.0}});
  const ActionPlan plan = env.PlanAction(PixelAction(0.25, 0.0));
  EXPECT_NEAR(plan.blade_target_m.x_m, 0.05, 1e-6);
  EXPECT_NEAR(plan.blade_target_m.y_m, 0.0, 1e-6);
  ASSERT_EQ(plan.waypoints_m.size(), 2u);
  EXPECT_NEAR(plan.waypoints_m[1].x_m, 0.05 - kRobotRadius_m, 1e-6);
  EXPECT_TRUE(plan.straight_line);
  EXPECT_NEAR(env.Scene()->robot.x_m, -0.2, 1e-6);
}

struct Trace {
  std::vector<std::vector<float>> observations;
  std::vector<StepInfo> infos;
};

Trace RunRandomActions(const std::string& env_name, std::uint64_t seed, int steps) {
  Environment env(PresetConfig(env_name));
  std::mt19937 random(static_cast<unsigned>(seed));
  std::uniform_int_distribution<int> action(0, env.spec().num_actions - 1);
  Trace trace;
  trace.observations.push_back(env.Reset(seed).data);
  for (int k = 0; k < steps; ++k) {
    StepResult result = env.Step(action(random));
    trace.observations.push_back(std::move(result.observation.data));
    trace.infos.push_back(result.info);
    if (result.info.done) trace.observations.push_back(env.Reset().data);
  }
  return trace;
}

void ExpectSame(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.observations.size(), b.observations.size());
  for (std::size_t k = 0; k < a.observations.size(); ++k) {
    ASSERT_EQ(0,
              std::memcmp(a.observations[k].data(), b.observations[k].data(), a.observations[k].size() * sizeof(float)))
        << "observation " << k;
  }
  for (std::size_t k = 0; k < a.infos.size(); ++k) {
    EXPECT_EQ(a.infos[k].reward, b.infos[k].reward) << k;
    EXPECT_EQ(a.infos[k].distance_m, b.infos[k].distance_m) << k;
    EXPECT_EQ(a.infos[k].cumulative_cubes, b.infos[k].cumulative_cubes) << k;
    EXPECT_EQ(a.infos[k].collision, b.infos[k].collision) << k;
  }
}

TEST(Environment, DeterministicAcrossRunsAndThreads) {
  const Trace reference = RunRandomActions("LargeColumns", 11, 25);
  ExpectSame(reference, RunRandomActions("LargeColumns", 11, 25));
  std::vector<Trace> parallel(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&parallel, t] { parallel[t] = RunRandomActions("LargeColumns", 11, 25); });
  for (auto& thread : threads) thread.join();
  for (const Trace& trace : parallel) ExpectSame(reference, trace);
  // And reseeding gives the same episode whatever came before.
  Environment env(PresetConfig("LargeColumns"));
  env.Reset(5);
  env.Step(kAhead);
  const std::vector<float> first = env.Reset(11).data;
  EXPECT_EQ(first, reference.observations[0]);
}

}  // namespace
}  // namespace sam::sim
