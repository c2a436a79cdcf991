// Short real training runs (small network, in-process SmallEmpty): outputs, resume equals an
// uninterrupted run, parallel instances.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "learner/outputs/tensorboard_writer.h"
#include "learner/q_networks/torchscript_policy.h"
#include "learner/training/trainer.h"
#include "learner/vector_env/vector_env.h"
#include "tests/learner/training/tiny_run.h"

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

TEST(Training, ShortRunWritesItsOutputs) {
  const TrainerOptions options = Options("sam_training_outputs");
  const TrainerResult result = Train(options);
  EXPECT_EQ(result.transitions, 40);
  EXPECT_EQ(result.losses.size(), 30u);
  EXPECT_GE(result.episodes, 1);  // the inactivity cutoff of 6 ends episodes quickly
  // Acting, sampling and updating each took time, and together no more than the run.
  EXPECT_GT(result.acting_s, 0.0);
  EXPECT_GT(result.sampling_s, 0.0);
  EXPECT_GT(result.updating_s, 0.0);
  EXPECT_LE(result.acting_s + result.sampling_s + result.updating_s, result.wall_s);
  const fs::path out(options.out_dir);
  for (const char* file :
       {"config.yml", "episodes.csv", "steps.csv", "policy.pt", "success", "q_map_latest.png", "checkpoints/latest"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  EXPECT_EQ(CountLines(out / "steps.csv"), 1 + 40 / 5);
  EXPECT_EQ(CountLines(out / "episodes.csv"), 1 + result.episodes);
  // The two newest checkpoints are kept.
  int checkpoints = 0;
  for (const auto& entry : fs::directory_iterator(out / "checkpoints")) checkpoints += entry.is_directory();
  EXPECT_EQ(checkpoints, 2);
  EXPECT_TRUE(fs::exists(out / "checkpoints/checkpoint_00000040/replay_buffer.bin"));
  EXPECT_TRUE(fs::exists(out / "checkpoints/checkpoint_00000030/manifest.json"));
  // TensorBoard: scalars in train/, Q-map images in visualization/.
  for (const char* sub : {"train", "visualization"}) {
    int records = 0;
    for (const auto& entry : fs::directory_iterator(out / "tensorboard" / sub)) {
      records += static_cast<int>(ReadTfRecords(entry.path().string()).size());
    }
    EXPECT_GT(records, 1) << sub;
  }
  // The exported policy answers a Q value per pixel.
  TorchScriptPolicy policy((out / "policy.pt").string(), 4, 96, 96, "cpu");
  EXPECT_EQ(policy.num_actions(), 96 * 96);
}

TEST(Training, ResumeMatchesTheUninterruptedRun) {
  TrainerOptions whole = Options("sam_training_whole");
  whole.config.env.inactivity_cutoff = 15;  // longer episodes: checkpoints fall mid-episode
  const TrainerResult uninterrupted = Train(whole);
  for (const std::int64_t stop : {20, 30}) {
    TrainerOptions first = Options("sam_training_resumed");
    first.config = whole.config;
    first.stop_after_transitions = stop;  // a checkpoint is written there, then the process "dies"
    const TrainerResult before = Train(first);
    EXPECT_EQ(before.transitions, stop);
    TrainerOptions second = first;
    second.stop_after_transitions = -1;
    second.resume = true;
    const TrainerResult after = Train(second);
    EXPECT_EQ(after.transitions, 40);
    ASSERT_EQ(before.losses.size() + after.losses.size(), uninterrupted.losses.size());
    for (std::size_t i = 0; i < uninterrupted.losses.size(); ++i) {
      const double resumed = i < before.losses.size() ? before.losses[i] : after.losses[i - before.losses.size()];
      EXPECT_EQ(resumed, uninterrupted.losses[i]) << "stop " << stop << ", gradient step " << i;
    }
    EXPECT_EQ(after.episodes, uninterrupted.episodes);
  }
}

TEST(Training, ResumeWithoutCheckpointFails) {
  TrainerOptions options = Options("sam_training_no_checkpoint");
  options.resume = true;
  EXPECT_THROW(Train(options), std::runtime_error);
}

}  // namespace
}  // namespace sam::learner

namespace sam::learner {
namespace {

TEST(Training, ParallelInProcessInstancesAllContribute) {
  TrainerOptions options = Options("sam_training_two_envs");
  options.num_envs = 2;
  const TrainerResult result = Train(options);
  EXPECT_EQ(result.transitions, 40);
  ASSERT_EQ(result.transitions_per_slot.size(), 2u);
  EXPECT_EQ(result.transitions_per_slot[0] + result.transitions_per_slot[1], 40);
  EXPECT_GT(result.transitions_per_slot[0], 10);
  EXPECT_GT(result.transitions_per_slot[1], 10);
}

}  // namespace
}  // namespace sam::learner
