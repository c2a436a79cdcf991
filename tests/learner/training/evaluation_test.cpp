// Evaluation of an exported policy: seeded episodes, the JSON summary, the curve, the pictures.
#include "learner/training/evaluation.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "learner/q_networks/torchscript_policy.h"
#include "learner/training/trainer.h"
#include "learner/vector_env/vector_env.h"
#include "tests/learner/training/tiny_run.h"

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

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
  // Every step of every episode is in the behaviour counts, each with the pixel it chose.
  int steps = 0;
  for (const auto& e : c1.episodes) steps += e.steps;
  EXPECT_EQ(c1.behaviour.steps, steps);
  std::int64_t targets = 0;
  for (std::int64_t n : c1.behaviour.targets) targets += n;
  EXPECT_EQ(targets, steps);
  const std::string json = EvaluationJson(a);
  for (const char* key : {"\"cubes_per_episode\"", "\"mean\"", "\"std\"", "\"mean_distance_m\"",
                          "\"steps_per_episode\"", "\"behaviour\"", "\"collision_share\"", "\"target_share\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  EXPECT_EQ(json.find("\"weights\""), std::string::npos) << "not measured, not written";
  EvaluationResult measured = a;
  measured.weights = MeasureWeightHealth({{"conv_weight", {1, 1, 1, 2}, {0.0f, 1.0f}}});
  const std::string with_weights = EvaluationJson(measured);
  EXPECT_NE(with_weights.find("\"share_near_zero\": 0.5"), std::string::npos) << with_weights;
  EXPECT_NE(with_weights.find("\"conv_weight\""), std::string::npos) << with_weights;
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
