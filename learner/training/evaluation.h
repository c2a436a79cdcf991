// Evaluation as the paper evaluates (docs/LEARNER.md, "Evaluate"): episodes drawn from consecutive seeds starting at
// `seed` (the same layouts for every model), epsilon-greedy with epsilon 0.01 through the actor
// loop training uses (actor_loop.h); cubes per episode, distance travelled, and the
// cubes-delivered-versus-distance curve.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "learner/q_networks/q_function.h"
#include "learner/q_networks/weight_health.h"
#include "learner/training/policy_behaviour.h"
#include "learner/vector_env/vector_env.h"

namespace sam::learner {

struct EvaluationOptions {
  int episodes = 20;
  std::uint64_t seed = 0;
  double epsilon = 0.01;
  std::string video_path_stem;  // non-empty: video of the first episode (in-process instances only)
  std::string pictures_dir;     // non-empty: state + Q-map picture of the first episode's greedy steps
  int max_pictures = 50;
  int max_steps_per_episode = 100000;  // safety net; the environment's inactivity cutoff ends episodes
  // The environment's penalties, to tell what the cubes earned in a step (policy_behaviour.h).
  double collision_penalty = 0.25;
  double nonmovement_penalty = 0.25;
};

struct CurvePoint {
  double distance_m = 0.0;  // cumulative in the episode
  int cubes = 0;            // cumulative in the episode
};

struct EpisodeEvaluation {
  std::uint64_t seed = 0;
  int cubes = 0;
  double distance_m = 0.0;
  double reward = 0.0;
  int steps = 0;
  std::vector<CurvePoint> curve;  // after each step
};

struct EvaluationResult {
  std::vector<EpisodeEvaluation> episodes;  // in seed order
  double mean_cubes = 0.0;
  double std_cubes = 0.0;  // population standard deviation over episodes
  double mean_distance_m = 0.0;
  double mean_steps = 0.0;
  std::string video;                    // what was written, if anything
  BehaviourCounts behaviour;            // over every step of every episode
  std::optional<WeightHealth> weights;  // the policy's, when the caller measured it (not for random actions)
};

// `policy` null: uniformly random actions.
EvaluationResult Evaluate(QFunction* policy, VectorEnv& env, const EvaluationOptions& options);

std::string EvaluationJson(const EvaluationResult& result);
void WriteCurveCsv(const EvaluationResult& result, const std::string& path);
void WriteCurvePng(const EvaluationResult& result, const std::string& path);

}  // namespace sam::learner
