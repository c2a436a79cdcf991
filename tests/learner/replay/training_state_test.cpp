// What a checkpoint keeps besides networks and replay: every field through state.json and back,
// the generators continuing where they stopped, episode seeds, and malformed files refused.
#include "learner/replay/training_state.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

namespace sam::learner {
namespace {

TrainingState TwoSlotState() {
  TrainingState state;
  state.timestep = 12345;
  state.episodes = 67;
  state.train_steps = 8901;
  state.lost_episodes = 2;
  state.action_rng.seed(11);
  state.replay_rng.seed(12);
  state.action_rng.discard(5);
  state.recent_cubes = {3.0, 0.5, 10.0};
  SlotState first;
  first.needs_reset = false;
  first.episode_seed = 0xFFFFFFFFFFFFFFFFULL;  // the largest seed survives JSON
  first.episodes_started = 4;
  first.episode_actions = {0, 9215, 4660};
  first.current_frame = 77;
  first.episode_reward = -1.25;
  first.episode_cubes = 3;
  first.episode_distance_m = 4.5;
  first.episode_steps = 3;
  state.slots = {first, SlotState{}};
  return state;
}

TEST(TrainingState, EveryFieldRoundTripsThroughJson) {
  TrainingState state = TwoSlotState();
  const TrainingState back = TrainingStateFromJson(TrainingStateToJson(state));
  EXPECT_EQ(back.timestep, 12345);
  EXPECT_EQ(back.episodes, 67);
  EXPECT_EQ(back.train_steps, 8901);
  EXPECT_EQ(back.lost_episodes, 2);
  EXPECT_EQ(back.recent_cubes, state.recent_cubes);
  ASSERT_EQ(back.slots.size(), 2u);
  const SlotState& slot = back.slots[0];
  EXPECT_FALSE(slot.needs_reset);
  EXPECT_EQ(slot.episode_seed, 0xFFFFFFFFFFFFFFFFULL);
  EXPECT_EQ(slot.episodes_started, 4);
  EXPECT_EQ(slot.episode_actions, (std::vector<int>{0, 9215, 4660}));
  EXPECT_EQ(slot.current_frame, 77);
  EXPECT_EQ(slot.episode_reward, -1.25);
  EXPECT_EQ(slot.episode_cubes, 3);
  EXPECT_EQ(slot.episode_distance_m, 4.5);
  EXPECT_EQ(slot.episode_steps, 3);
  EXPECT_TRUE(back.slots[1].needs_reset);
  EXPECT_EQ(back.slots[1].current_frame, SlotState{}.current_frame);
  // The generators go on with the numbers they would have drawn.
  TrainingState resumed = TrainingStateFromJson(TrainingStateToJson(state));
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(resumed.action_rng(), state.action_rng());
    EXPECT_EQ(resumed.replay_rng(), state.replay_rng());
  }
}

TEST(TrainingState, EpisodeSeedsAreFixedAndDifferPerRunSlotAndEpisode) {
  EXPECT_EQ(EpisodeSeed(1, 0, 0), EpisodeSeed(1, 0, 0));
  std::set<std::uint64_t> seeds;
  for (std::uint64_t run = 0; run < 4; ++run) {
    for (int slot = 0; slot < 4; ++slot) {
      for (std::int64_t episode = 0; episode < 16; ++episode) seeds.insert(EpisodeSeed(run, slot, episode));
    }
  }
  EXPECT_EQ(seeds.size(), 4u * 4 * 16);
}

TEST(TrainingState, AMalformedFileIsRefusedAsMalformed) {
  for (const std::string& text : {std::string("not json"), std::string("{}"), std::string(R"({"timestep": "x"})")}) {
    try {
      TrainingStateFromJson(text);
      FAIL() << "accepted: " << text;
    } catch (const std::runtime_error& error) {
      EXPECT_NE(std::string(error.what()).find("state.json is malformed"), std::string::npos) << error.what();
    }
  }
  std::string text = TrainingStateToJson(TwoSlotState());
  const std::string rng = "\"action_rng\": \"";
  const std::size_t at = text.find(rng);
  ASSERT_NE(at, std::string::npos) << text;
  text.insert(at + rng.size(), "x");
  try {
    TrainingStateFromJson(text);
    FAIL() << "a malformed generator state was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("malformed generator state"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace sam::learner
