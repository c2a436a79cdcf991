// The end of a step on hand-built cases: the collision and non-movement penalties, the
// inactivity count that a delivered cube resets, done / truncated, and the running totals.
#include "server/sim/step_bookkeeping.h"

#include <gtest/gtest.h>

#include "server/sim/constants.h"

namespace sam::sim {
namespace {

// A step that drove `distance_m` in completed segments and delivered nothing.
StepEnd Drove(double distance_m) {
  StepEnd end;
  end.distance_m = distance_m;
  end.completed_segments_m = distance_m;
  end.remaining_cubes = 5;
  return end;
}

TEST(StepBookkeeping, AClearMoveKeepsItsCubeRewardAndCountsMinisteps) {
  EnvConfig config;
  StepEnd end = Drove(0.5);
  end.cube_reward = 1.3;
  StepInfo info;
  info.cubes = 1;
  int inactivity = 7;
  FinishStepInfo(config, StepInfo{}, end, inactivity, info);
  EXPECT_DOUBLE_EQ(info.reward, 1.3);
  EXPECT_FALSE(info.nonmovement);
  EXPECT_EQ(inactivity, 0);  // a delivered cube resets it
  EXPECT_EQ(info.inactivity, 0);
  EXPECT_DOUBLE_EQ(info.distance_m, 0.5);
  EXPECT_DOUBLE_EQ(info.ministeps, 0.5 / config.ministep_size);
  EXPECT_FALSE(info.done);
  EXPECT_FALSE(info.truncated);
}

TEST(StepBookkeeping, ACollisionCostsTheCollisionPenalty) {
  EnvConfig config;
  config.collision_penalty = 0.3;
  StepEnd end = Drove(0.2);
  end.cube_reward = 0.1;
  StepInfo info;
  info.collision = true;
  int inactivity = 0;
  FinishStepInfo(config, StepInfo{}, end, inactivity, info);
  EXPECT_DOUBLE_EQ(info.reward, 0.1 - 0.3);
  EXPECT_FALSE(info.nonmovement);
  EXPECT_EQ(inactivity, 1);
}

TEST(StepBookkeeping, NotMovingCostsTheNonmovementPenaltyAndBothPenaltiesAdd) {
  EnvConfig config;
  config.collision_penalty = 0.25;
  config.nonmovement_penalty = 0.5;
  // Less than 5 mm in completed segments and less than 1 degree of turn.
  StepEnd end = Drove(kNonmovementDistance_m * 0.9);
  end.turn_rad = kNonmovementTurn_rad * 0.9;
  StepInfo info;
  int inactivity = 0;
  FinishStepInfo(config, StepInfo{}, end, inactivity, info);
  EXPECT_TRUE(info.nonmovement);
  EXPECT_DOUBLE_EQ(info.reward, -0.5);
  info = StepInfo{};
  info.collision = true;
  FinishStepInfo(config, StepInfo{}, end, inactivity, info);
  EXPECT_DOUBLE_EQ(info.reward, -0.75);
}

TEST(StepBookkeeping, ATurnOnTheSpotOrAPathCutShortDecidesNonmovementAndTheDiscount) {
  EnvConfig config;
  StepInfo info;
  int inactivity = 0;
  StepEnd turn = Drove(0.0);
  turn.turn_rad = -kNonmovementTurn_rad * 2;  // a turn in either direction counts as a move
  FinishStepInfo(config, StepInfo{}, turn, inactivity, info);
  EXPECT_FALSE(info.nonmovement);
  // Driven 0.2 m, but the segment was cut short: it counts nothing.
  StepEnd cut = Drove(0.2);
  cut.completed_segments_m = 0.0;
  info = StepInfo{};
  FinishStepInfo(config, StepInfo{}, cut, inactivity, info);
  EXPECT_TRUE(info.nonmovement);
  EXPECT_DOUBLE_EQ(info.distance_m, 0.2);  // still reported as driven
  EXPECT_DOUBLE_EQ(info.ministeps, 0.0);   // but not discounted, as the authors count it
  // One segment finished (0.15 m), the next cut short after 0.05 m.
  StepEnd partly = Drove(0.2);
  partly.completed_segments_m = 0.15;
  info = StepInfo{};
  FinishStepInfo(config, StepInfo{}, partly, inactivity, info);
  EXPECT_DOUBLE_EQ(info.ministeps, 0.15 / config.ministep_size);
}

TEST(StepBookkeeping, ClearingTheLastCubeIsDoneAndNotTruncated) {
  EnvConfig config;
  StepEnd end = Drove(0.3);
  end.cube_reward = 1.0;
  end.remaining_cubes = 0;
  StepInfo info;
  info.cubes = 1;
  int inactivity = 0;
  FinishStepInfo(config, StepInfo{}, end, inactivity, info);
  EXPECT_TRUE(info.done);
  EXPECT_FALSE(info.truncated);
}

TEST(StepBookkeeping, TheInactivityCutoffEndsTheEpisodeTruncated) {
  EnvConfig config;
  config.inactivity_cutoff = 3;
  int inactivity = 0;
  for (int step = 1; step <= 3; ++step) {
    StepInfo info;
    FinishStepInfo(config, StepInfo{}, Drove(0.1), inactivity, info);
    EXPECT_EQ(info.inactivity, step);
    EXPECT_EQ(info.done, step == 3) << "step " << step;
    EXPECT_EQ(info.truncated, step == 3) << "step " << step;
  }
}

TEST(StepBookkeeping, TotalsAddThisStepToThePreviousStepsTotals) {
  EnvConfig config;
  StepInfo previous;
  previous.cumulative_cubes = 4;
  previous.cumulative_distance_m = 2.5;
  previous.cumulative_reward = 3.0;
  StepEnd end = Drove(0.25);
  end.cube_reward = 2.0;
  StepInfo info;
  info.cubes = 2;
  info.collision = true;
  int inactivity = 0;
  FinishStepInfo(config, previous, end, inactivity, info);
  EXPECT_EQ(info.cumulative_cubes, 6);
  EXPECT_DOUBLE_EQ(info.cumulative_distance_m, 2.75);
  EXPECT_DOUBLE_EQ(info.cumulative_reward, 3.0 + 2.0 - config.collision_penalty);
}

}  // namespace
}  // namespace sam::sim
