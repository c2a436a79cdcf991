#include "server/sim/rewards.h"

#include <gtest/gtest.h>

#include <vector>

#include "server/sim/constants.h"
#include "server/sim/layout.h"

namespace sam::sim {
namespace {

constexpr double kOnTheFloor_m = kCubeWidth_m / 2;

// SmallEmpty's room, configuration space and receptacle field, nothing occupied yet.
struct Room {
  EnvConfig config = PresetConfig("SmallEmpty");
  Vec2 receptacle = ReceptacleCenter(config.room_length, config.room_width);
  MapGeometry geometry{config.room_length, config.room_width};
  ConfigurationSpace cspace{geometry, config.room_length, config.room_width};
  ShortestPathField receptacle_field;

  Room() { receptacle_field.Compute(cspace.free(), cspace.NearestFree(geometry.PositionToPixel(receptacle))); }
};

TEST(Rewards, ACubeOnTheFloorIsInPlayAndOneAboveTheWallsOrSunkIsNot) {
  EXPECT_FALSE(CubeOutOfPlay(kOnTheFloor_m));
  EXPECT_TRUE(CubeOutOfPlay(kWallHeight_m + 0.5 * kCubeWidth_m));
  EXPECT_TRUE(CubeOutOfPlay(kCubeWidth_m / 5));
}

TEST(Rewards, EuclideanPartialRewardsThenOnePerDeliveredCubeAndNothingForOneOutOfPlay) {
  Room room;
  room.config.use_shortest_path_partial_rewards = false;
  StepCubeRewards rewards(room.config, room.receptacle);
  const Vec2 closer_start{-0.2, 0.0}, closer_end{-0.1, 0.05};
  const Vec2 lost_start{0.0, 0.1};
  const Vec2 delivered_start{0.3, 0.1}, delivered_end = room.receptacle;
  rewards.Start({{0, closer_start, kOnTheFloor_m}, {1, lost_start, kOnTheFloor_m}, {2, delivered_start, kOnTheFloor_m}},
                room.cspace, room.receptacle_field);
  const CubeStepOutcome outcome = rewards.Finish(
      {{0, closer_end, kOnTheFloor_m}, {1, lost_start, kWallHeight_m + kCubeWidth_m}, {2, delivered_end, kOnTheFloor_m}},
      room.cspace, room.receptacle_field);

  const double scale = room.config.partial_rewards_scale;
  double expected = 0.0;
  expected += scale * (Distance(closer_start, room.receptacle) - Distance(closer_end, room.receptacle));
  expected += scale * (Distance(delivered_start, room.receptacle) - Distance(delivered_end, room.receptacle));
  expected += 1.0;
  EXPECT_EQ(outcome.reward, expected);
  EXPECT_EQ(outcome.out_of_play, std::vector<int>{1});
  EXPECT_EQ(outcome.delivered, std::vector<int>{2});
}

TEST(Rewards, WithoutPartialRewardsOnlyDeliveriesCount) {
  Room room;
  room.config.partial_rewards_scale = 0.0;
  StepCubeRewards rewards(room.config, room.receptacle);
  rewards.Start({{0, {-0.2, 0.0}, kOnTheFloor_m}, {3, {0.3, 0.1}, kOnTheFloor_m}}, room.cspace, room.receptacle_field);
  const CubeStepOutcome outcome = rewards.Finish({{0, {0.0, 0.0}, kOnTheFloor_m}, {3, room.receptacle, kOnTheFloor_m}},
                                                 room.cspace, room.receptacle_field);
  EXPECT_EQ(outcome.reward, 1.0);
  EXPECT_TRUE(outcome.out_of_play.empty());
  EXPECT_EQ(outcome.delivered, std::vector<int>{3});
}

// The step's views grow the configuration space around where the cube ends up; the partial
// reward still measures both ends over the space the step started from.
TEST(Rewards, ShortestPathDistancesAreOverTheConfigurationSpaceTheStepStartedFrom) {
  Room room;
  ASSERT_TRUE(room.config.use_shortest_path_partial_rewards);
  const ConfigurationSpace start_cspace = room.cspace;
  const Vec2 start{-0.3, 0.0}, end{0.0, 0.0};
  StepCubeRewards rewards(room.config, room.receptacle);
  rewards.Start({{0, start, kOnTheFloor_m}}, room.cspace, room.receptacle_field);
  rewards.BeforeConfigurationSpaceChanges(room.cspace);
  ASSERT_TRUE(room.cspace.AddOccupiedPixels({room.geometry.PositionToPixel(end)}));

  const auto over_start = [&](Vec2 position) {
    return *CubeDistanceToReceptacle_m(room.config, position, room.receptacle, &start_cspace, &room.receptacle_field);
  };
  const auto end_over_grown =
      CubeDistanceToReceptacle_m(room.config, end, room.receptacle, &room.cspace, &room.receptacle_field);
  ASSERT_TRUE(end_over_grown.has_value());
  ASSERT_NE(*end_over_grown, over_start(end));  // else the test could not tell the spaces apart

  const CubeStepOutcome outcome = rewards.Finish({{0, end, kOnTheFloor_m}}, room.cspace, room.receptacle_field);
  EXPECT_EQ(outcome.reward, room.config.partial_rewards_scale * (over_start(start) - over_start(end)));
}

// Without a change to the space, nothing is copied and the current space is the start's.
TEST(Rewards, AnUnchangedSpaceIsUsedAsItIs) {
  Room room;
  const Vec2 start{-0.3, 0.0}, end{-0.1, 0.1};
  StepCubeRewards rewards(room.config, room.receptacle);
  rewards.Start({{0, start, kOnTheFloor_m}}, room.cspace, room.receptacle_field);
  const CubeStepOutcome outcome = rewards.Finish({{0, end, kOnTheFloor_m}}, room.cspace, room.receptacle_field);
  const auto distance = [&](Vec2 position) {
    return *CubeDistanceToReceptacle_m(room.config, position, room.receptacle, &room.cspace, &room.receptacle_field);
  };
  EXPECT_EQ(outcome.reward, room.config.partial_rewards_scale * (distance(start) - distance(end)));
  EXPECT_GT(outcome.reward, 0.0);
}

}  // namespace
}  // namespace sam::sim
