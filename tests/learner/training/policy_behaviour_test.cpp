// The behaviour counts of an evaluation on hand-made states and step infos: what the chosen
// pixel shows, repeats within an episode only, and the cubes' share of a step's reward.
#include "learner/training/policy_behaviour.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace sam::learner {
namespace {

// A 4x10x10 state: free floor everywhere, an obstacle at (0, 0) and a cube at (5, 5).
sim::Observation SmallState() {
  sim::Observation state;
  state.channels = 4;
  state.height = 10;
  state.width = 10;
  state.data.assign(4 * 10 * 10, 0.0f);
  for (int p = 0; p < 100; ++p) state.data[p] = 1.0f / 8;
  state.data[0] = 2.0f / 8;
  state.data[5 * 10 + 5] = 4.0f / 8;
  state.data[9 * 10 + 9] = 0.0f;  // unseen
  return state;
}

TEST(PolicyBehaviour, TheChosenPixelsClassAndWhetherACubeIsNear) {
  BehaviourRecorder recorder(0.25, 0.25);
  const sim::Observation state = SmallState();
  recorder.StartEpisode(0);
  recorder.Chose(0, 5 * 10 + 5, state, true);  // on the cube
  recorder.Chose(0, 5 * 10 + 8, state, true);  // floor, 3 px from the cube
  recorder.Chose(0, 0, state, true);           // the obstacle, far from the cube
  recorder.Chose(0, 99, state, true);          // unseen
  const BehaviourCounts& counts = recorder.counts();
  EXPECT_EQ(counts.targets[static_cast<int>(TargetKind::kCube)], 1);
  EXPECT_EQ(counts.targets[static_cast<int>(TargetKind::kFloor)], 1);
  EXPECT_EQ(counts.targets[static_cast<int>(TargetKind::kObstacle)], 1);
  EXPECT_EQ(counts.targets[static_cast<int>(TargetKind::kUnseen)], 1);
  EXPECT_EQ(counts.targets_near_cube, 2);
}

TEST(PolicyBehaviour, RepeatsCountWithinAnEpisodeAndASlotOnly) {
  BehaviourRecorder recorder(0.25, 0.25);
  const sim::Observation state = SmallState();
  recorder.StartEpisode(0);
  recorder.StartEpisode(1);
  recorder.Chose(0, 7, state, false);
  recorder.Chose(1, 7, state, false);  // another slot: not a repeat
  recorder.Chose(0, 7, state, false);  // a repeat
  recorder.StartEpisode(0);
  recorder.Chose(0, 7, state, false);  // a new episode: not a repeat
  EXPECT_EQ(recorder.counts().repeated_actions, 1);
  EXPECT_EQ(recorder.counts().targets_near_cube, 0);  // not a spatial map: no targets counted
}

TEST(PolicyBehaviour, ThePenaltiesAndDeliveriesAreTakenOutBeforeJudgingAPush) {
  BehaviourRecorder recorder(0.25, 0.5);
  sim::StepInfo collided_but_pushed;  // -0.25 for the collision, +0.1 from the cubes
  collided_but_pushed.collision = true;
  collided_but_pushed.reward = -0.15;
  recorder.Stepped(collided_but_pushed);
  sim::StepInfo delivered_one_pushed_another_away;  // +1 delivered, -0.2 from the cubes
  delivered_one_pushed_another_away.cubes = 1;
  delivered_one_pushed_another_away.reward = 0.8;
  recorder.Stepped(delivered_one_pushed_another_away);
  sim::StepInfo stood_still;  // -0.5 for not moving, nothing from the cubes
  stood_still.nonmovement = true;
  stood_still.reward = -0.5;
  recorder.Stepped(stood_still);
  const BehaviourCounts& counts = recorder.counts();
  EXPECT_EQ(counts.steps, 3);
  EXPECT_EQ(counts.collisions, 1);
  EXPECT_EQ(counts.nonmovements, 1);
  EXPECT_EQ(counts.delivering_steps, 1);
  EXPECT_EQ(counts.pushes_towards, 1);
  EXPECT_EQ(counts.pushes_away, 1);
  const nlohmann::json json = BehaviourJson(counts);
  EXPECT_DOUBLE_EQ(json["collision_share"].get<double>(), 1.0 / 3);
  EXPECT_DOUBLE_EQ(json["push_away_share"].get<double>(), 1.0 / 3);
  EXPECT_FALSE(json.contains("target_share"));  // no spatial targets were recorded
}

}  // namespace
}  // namespace sam::learner
