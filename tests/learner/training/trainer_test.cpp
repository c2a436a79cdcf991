// Short real training runs (small network, in-process SmallEmpty): outputs, resume equals an
// uninterrupted run, TorchScript policy evaluation.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "learner/config/config_loading.h"
#include "learner/training/evaluation.h"
#include "learner/outputs/tensorboard_writer.h"
#include "learner/q_networks/torchscript_policy.h"
#include "learner/training/trainer.h"
#include "learner/vector_env/vector_env.h"

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

LearnerConfig TinyConfig() {
  ConfigSources sources;
  sources.env_name = "SmallEmpty";
  sources.overrides = {"network=small",        "learning_starts=10",   "total_timesteps=30",
                       "batch_size=4",         "replay_buffer_size=64", "checkpoint_freq=10",
                       "target_update_freq=7", "exploration_timesteps=20", "log_freq_steps=5",
                       "inactivity_cutoff=6",  "visualization_freq_episodes=1", "seed=5"};
  return LoadConfig(sources);
}

TrainerOptions Options(const std::string& name) {
  TrainerOptions options;
  options.config = TinyConfig();
  options.out_dir = (fs::temp_directory_path() / name).string();
  fs::remove_all(options.out_dir);
  options.device = "cpu";
  options.show_progress = false;
  return options;
}

int CountLines(const fs::path& path) {
  std::ifstream in(path);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines;
}

TEST(Training, ShortRunWritesItsOutputs) {
  const TrainerOptions options = Options("sam_training_outputs");
  const TrainerResult result = Train(options);
  EXPECT_EQ(result.transitions, 40);
  EXPECT_EQ(result.losses.size(), 30u);
  EXPECT_GE(result.episodes, 1);  // the inactivity cutoff of 6 ends episodes quickly
  const fs::path out(options.out_dir);
  for (const char* file : {"config.yml", "episodes.csv", "steps.csv", "policy.pt", "success", "q_map_latest.png",
                           "checkpoints/latest"}) {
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

TEST(Evaluation, SameSeedsSameEpisodesAndTheJsonSummary) {
  TrainerOptions options = Options("sam_training_for_eval");
  Train(options);
  const LearnerConfig config = TinyConfig();
  auto env = MakeInProcessVectorEnv(config.env, 2);
  TorchScriptPolicy policy((fs::path(options.out_dir) / "policy.pt").string(), 4, 96, 96, "cpu");
  EvaluationOptions eval;
  eval.episodes = 3;
  eval.video_path_stem = (fs::path(options.out_dir) / "episode_0").string();
  eval.pictures_dir = (fs::path(options.out_dir) / "q_maps").string();
  eval.max_pictures = 2;
  const EvaluationResult a = Evaluate(&policy, *env, eval);
  int pictures = 0;
  for (const auto& entry : fs::directory_iterator(eval.pictures_dir)) pictures += entry.path().extension() == ".png";
  EXPECT_EQ(pictures, 2);
  eval.pictures_dir.clear();
  ASSERT_EQ(a.episodes.size(), 3u);
  EXPECT_EQ(a.episodes[0].seed, 0u);
  EXPECT_EQ(a.episodes[2].seed, 2u);
  EXPECT_FALSE(a.video.empty());
  EXPECT_TRUE(fs::exists(a.video));
  auto single = MakeInProcessVectorEnv(config.env, 1);
  eval.video_path_stem.clear();
  const EvaluationResult b = Evaluate(&policy, *single, eval);
  // Episodes depend on their seeds, not on how many instances ran them... except for the
  // epsilon draws, which interleave differently; with epsilon 0 they must match exactly.
  eval.epsilon = 0.0;
  const EvaluationResult c1 = Evaluate(&policy, *env, eval);
  const EvaluationResult c2 = Evaluate(&policy, *single, eval);
  for (int e = 0; e < 3; ++e) {
    EXPECT_EQ(c1.episodes[e].cubes, c2.episodes[e].cubes);
    EXPECT_EQ(c1.episodes[e].steps, c2.episodes[e].steps);
    EXPECT_DOUBLE_EQ(c1.episodes[e].distance_m, c2.episodes[e].distance_m);
  }
  const std::string json = EvaluationJson(a);
  for (const char* key : {"\"cubes_per_episode\"", "\"mean\"", "\"std\"", "\"mean_distance_m\"", "\"steps_per_episode\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  const std::string csv = (fs::path(options.out_dir) / "curve.csv").string();
  const std::string png = (fs::path(options.out_dir) / "curve.png").string();
  WriteCurveCsv(a, csv);
  WriteCurvePng(a, png);
  EXPECT_GT(fs::file_size(png), 1000u);
  EXPECT_GE(CountLines(csv), 1 + 3 + a.episodes[0].steps);
  // Random policy: no model.
  const EvaluationResult random = Evaluate(nullptr, *single, eval);
  EXPECT_EQ(random.episodes.size(), 3u);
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

TEST(ServerAddresses, NamesExpandToOneServerPerAddress) {
  EXPECT_EQ(ExpandServerAddresses({"localhost:50051"}), (std::vector<std::string>{"127.0.0.1:50051"}));
  EXPECT_EQ(ExpandServerAddresses({"10.1.2.3:7", "[::1]:9"}), (std::vector<std::string>{"10.1.2.3:7", "[::1]:9"}));
  EXPECT_THROW(ExpandServerAddresses({"no-such-host.invalid:1"}), std::runtime_error);
}

}  // namespace
}  // namespace sam::learner
