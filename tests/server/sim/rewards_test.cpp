// The reward terms the simulation owns on hand-built rooms: which cubes leave play, and the
// distance to the receptacle that partial rewards are paid on (Euclidean, or the shortest path
// over the step's starting configuration space, around what the robot has seen); and a step's cube
// bookkeeping (StepCubeRewards): deliveries, cubes out of play, partial rewards.
#include "server/sim/rewards.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "server/sim/constants.h"
#include "server/sim/layout.h"

namespace sam::sim {
namespace {

TEST(Rewards, ACubeLeavesPlayAboveTheWallTopOrSunkBelowAQuarterOfItsSize) {
  EXPECT_FALSE(CubeOutOfPlay(kCubeWidth_m / 2));  // resting on the floor
  EXPECT_FALSE(CubeOutOfPlay(kWallHeight_m));     // on top of a wall it is still in the room
  const double top_m = kWallHeight_m + 0.49 * kCubeWidth_m, floor_m = kCubeWidth_m / 4;
  EXPECT_FALSE(CubeOutOfPlay(top_m - 1e-6));
  EXPECT_TRUE(CubeOutOfPlay(top_m + 1e-6));
  EXPECT_FALSE(CubeOutOfPlay(floor_m + 1e-6));
  EXPECT_TRUE(CubeOutOfPlay(floor_m - 1e-6));
  EXPECT_TRUE(CubeOutOfPlay(-1.0));
}

TEST(Rewards, EuclideanPartialRewardsNeedNoMapsAndIgnoreObstacles) {
  EnvConfig config;
  config.use_shortest_path_partial_rewards = false;
  EXPECT_DOUBLE_EQ(CubeDistanceToReceptacle_m(config, {0.1, 0.2}, {0.4, -0.2}, nullptr, nullptr), 0.5);  // 3-4-5
}

// SmallEmpty's room; the receptacle 24 px (0.25 m) along +x from a cube, both at pixel centres.
class ShortestPathPartialRewards : public ::testing::Test {
 protected:
  ShortestPathPartialRewards()
      : geometry_(config_.room_length, config_.room_width),
        cspace_(geometry_, config_.room_length, config_.room_width) {}

  // The receptacle's field over the configuration space as it is now, and the distance from `cube`.
  double CubeDistance_m(Vec2 cube) {
    field_.Compute(cspace_.free(), cspace_.NearestFree(receptacle_pixel_));
    return CubeDistanceToReceptacle_m(config_, cube, receptacle(), &cspace_, &field_);
  }
  double CubeDistance_m() { return CubeDistance_m(geometry_.PixelCenter(cube_pixel_)); }
  Vec2 receptacle() const { return geometry_.PixelCenter(receptacle_pixel_); }

  // Obstacle pixels in column `col` from `first_row` to `last_row`.
  void AddWall(int col, int first_row, int last_row) {
    std::vector<Pixel> wall;
    for (int row = first_row; row <= last_row; ++row) wall.push_back({row, col});
    cspace_.AddOccupiedPixels(wall);
  }

  EnvConfig config_;
  MapGeometry geometry_;
  ConfigurationSpace cspace_;
  ShortestPathField field_;
  Pixel cube_pixel_{geometry_.rows() / 2, geometry_.cols() / 2};
  Pixel receptacle_pixel_{geometry_.rows() / 2, geometry_.cols() / 2 + 24};
};

TEST_F(ShortestPathPartialRewards, InAnOpenRoomItIsTheStraightLine) {
  ASSERT_TRUE(config_.use_shortest_path_partial_rewards);
  EXPECT_DOUBLE_EQ(CubeDistance_m(), 24 / kPixelsPerMeter);
}

TEST_F(ShortestPathPartialRewards, ItUsesTheExactPositionsNotTheirPixels) {
  // Off the pixel centres and along a diagonal the 8-connected grid metric is longer (here by
  // about 8%) and steps by whole pixels; the authors' distance is the straight line between the
  // exact positions.
  const Vec2 cube{receptacle().x_m - 0.2031, receptacle().y_m - 0.0917};
  EXPECT_NEAR(CubeDistance_m(cube), Distance(cube, receptacle()), 1e-12);
  const Vec2 moved{cube.x_m + 0.0013, cube.y_m};  // a fraction of a pixel
  EXPECT_NEAR(CubeDistance_m(cube) - CubeDistance_m(moved),
              Distance(cube, receptacle()) - Distance(moved, receptacle()), 1e-12);
  EXPECT_GT(CubeDistance_m(cube) - CubeDistance_m(moved), 0.0);
}

TEST_F(ShortestPathPartialRewards, ASeenWallBetweenMakesItTheWayAround) {
  // A 13 px wall across the line, half way; dilated by the robot radius (6 px) it is 25 px long.
  AddWall(cube_pixel_.col + 12, cube_pixel_.row - 6, cube_pixel_.row + 6);
  const double distance_m = CubeDistance_m();
  // The way crosses the wall's column at least 13 px off the line: at least twice the
  // hypotenuse of 12 px along and 13 px across.
  EXPECT_GT(distance_m, 2 * std::hypot(12.0, 13.0) / kPixelsPerMeter);
  // Simplified to its corners, it is no longer than the grid path, which takes 45-degree steps.
  EXPECT_LE(distance_m, field_.DistancePx(cube_pixel_) / kPixelsPerMeter + 1e-12);
}

TEST_F(ShortestPathPartialRewards, AWallAcrossTheWholeRoomLeavesTheStraightLine) {
  AddWall(cube_pixel_.col + 12, 0, geometry_.rows() - 1);
  EXPECT_DOUBLE_EQ(CubeDistance_m(), 24 / kPixelsPerMeter);  // the authors' fallback
}

TEST_F(ShortestPathPartialRewards, ACubeAgainstAWallIsMeasuredFromItsOwnPosition) {
  // The cube two pixels left of a short wall: inside its dilation, so not free itself. Its path
  // starts at the nearest free pixel, but the first segment starts at the cube itself.
  AddWall(cube_pixel_.col + 2, cube_pixel_.row - 3, cube_pixel_.row + 3);
  ASSERT_FALSE(cspace_.IsFree(cube_pixel_));
  const Vec2 cube = geometry_.PixelCenter(cube_pixel_);
  const double distance_m = CubeDistance_m(cube);
  EXPECT_GT(distance_m, 24 / kPixelsPerMeter);  // around the wall
  // Moving the cube along the wall changes the distance: no flat band next to obstacles.
  EXPECT_NE(CubeDistance_m(Vec2{cube.x_m, cube.y_m + 0.002}), distance_m);
}

// A step's cube bookkeeping.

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
  const CubeStepOutcome outcome = rewards.Finish({{0, closer_end, kOnTheFloor_m},
                                                  {1, lost_start, kWallHeight_m + kCubeWidth_m},
                                                  {2, delivered_end, kOnTheFloor_m}},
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

// A real station's camera decides what is delivered: the cubes the caller names are, if still in
// play, whether or not they are inside the receptacle's bounds; the others are not.
TEST(Rewards, TheCallersDeliveredCubesAreScoredInsteadOfTheReceptaclesBounds) {
  Room room;
  room.config.use_shortest_path_partial_rewards = false;
  StepCubeRewards rewards(room.config, room.receptacle);
  const Vec2 named_start{-0.2, 0.0}, named_end{-0.1, 0.0};
  const Vec2 unnamed_start{0.3, 0.1};
  const Vec2 lost_start{0.0, 0.1};
  rewards.Start({{0, named_start, kOnTheFloor_m}, {1, unnamed_start, kOnTheFloor_m}, {2, lost_start, kOnTheFloor_m}},
                room.cspace, room.receptacle_field);
  const CubeStepOutcome outcome = rewards.Finish({{0, named_end, kOnTheFloor_m},
                                                  {1, room.receptacle, kOnTheFloor_m},
                                                  {2, lost_start, kWallHeight_m + kCubeWidth_m}},
                                                 room.cspace, room.receptacle_field, std::set<int>{0, 2});

  const double scale = room.config.partial_rewards_scale;
  double expected = 0.0;
  expected += scale * (Distance(named_start, room.receptacle) - Distance(named_end, room.receptacle));
  expected += scale * (Distance(unnamed_start, room.receptacle) - Distance(room.receptacle, room.receptacle));
  expected += 1.0;
  EXPECT_EQ(outcome.reward, expected);
  EXPECT_EQ(outcome.delivered, std::vector<int>{0});
  EXPECT_EQ(outcome.out_of_play, std::vector<int>{2});
}

// The step's views grow the configuration space with a wall between where the cube ends up and
// the receptacle; the partial reward still measures both ends over the space the step started from.
TEST(Rewards, ShortestPathDistancesAreOverTheConfigurationSpaceTheStepStartedFrom) {
  Room room;
  ASSERT_TRUE(room.config.use_shortest_path_partial_rewards);
  const ConfigurationSpace start_cspace = room.cspace;
  const Vec2 start{-0.3, 0.0}, end{0.0, 0.0};
  StepCubeRewards rewards(room.config, room.receptacle);
  rewards.Start({{0, start, kOnTheFloor_m}}, room.cspace, room.receptacle_field);
  rewards.BeforeConfigurationSpaceChanges(room.cspace);
  std::vector<Pixel> wall;  // x = 0.2 m, from y = -0.05 m to the room's top wall: the way goes below it
  for (double y_m = -0.05; y_m <= room.config.room_width / 2; y_m += 0.5 / kPixelsPerMeter) {
    wall.push_back(room.geometry.PositionToPixel({0.2, y_m}));
  }
  ASSERT_TRUE(room.cspace.AddOccupiedPixels(wall));
  ShortestPathField grown_field;
  grown_field.Compute(room.cspace.free(), room.cspace.NearestFree(room.geometry.PositionToPixel(room.receptacle)));

  const auto over_start = [&](Vec2 position) {
    return CubeDistanceToReceptacle_m(room.config, position, room.receptacle, &start_cspace, &room.receptacle_field);
  };
  const double end_over_grown_m =
      CubeDistanceToReceptacle_m(room.config, end, room.receptacle, &room.cspace, &grown_field);
  EXPECT_DOUBLE_EQ(over_start(end), Distance(end, room.receptacle));  // open: the straight line
  ASSERT_GT(end_over_grown_m, over_start(end) + 0.05);                // around the wall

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
    return CubeDistanceToReceptacle_m(room.config, position, room.receptacle, &room.cspace, &room.receptacle_field);
  };
  EXPECT_EQ(outcome.reward, room.config.partial_rewards_scale * (distance(start) - distance(end)));
  EXPECT_GT(outcome.reward, 0.0);
}

}  // namespace
}  // namespace sam::sim
