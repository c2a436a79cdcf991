#include "learner/training/evaluation.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "learner/outputs/episode_video.h"
#include "learner/outputs/q_map_picture.h"
#include "learner/training/actor_loop.h"
#include "server/files/atomic_file.h"
#include "server/pictures/pictures.h"

namespace sam::learner {

EvaluationResult Evaluate(QFunction* policy, VectorEnv& env, const EvaluationOptions& options) {
  const sim::EnvSpec& spec = env.spec();
  if (policy && policy->num_actions() != spec.num_actions) {
    throw std::invalid_argument("the policy has " + std::to_string(policy->num_actions()) +
                                " actions but the environment has " + std::to_string(spec.num_actions));
  }
  std::mt19937_64 rng(options.seed);
  EvaluationResult result;
  result.episodes.resize(options.episodes);
  struct Slot {
    int episode = -1;  // index into result.episodes, -1 = idle
    bool needs_reset = true;
  };
  std::vector<Slot> slots(env.size());
  int next_episode = 0, finished = 0, pictures_written = 0;
  std::unique_ptr<EpisodeVideo> video;
  ActorLoop actor(env, policy);
  BehaviourRecorder behaviour(options.collision_penalty, options.nonmovement_penalty);
  std::vector<sim::Observation> chosen_on(env.size());  // each stepping slot's state before its step
  const bool dense_map = spec.num_actions == spec.height * spec.width;
  const ActorLoop::GreedyObserver picture_of_first_episode = [&](const SlotCommand& command,
                                                                 const sim::Observation& state, const float* q) {
    if (options.pictures_dir.empty() || slots[command.slot].episode != 0 || pictures_written >= options.max_pictures ||
        !dense_map) {
      return;
    }
    char name[48];
    std::snprintf(name, sizeof(name), "q_map_step_%04d.png", result.episodes[0].steps);
    std::filesystem::create_directories(options.pictures_dir);
    WritePicture(StateAndQMapPicture(state, std::vector<float>(q, q + spec.num_actions), command.action),
                 (std::filesystem::path(options.pictures_dir) / name).string());
    ++pictures_written;
  };
  while (finished < options.episodes) {
    std::vector<SlotCommand> commands;
    for (int s = 0; s < env.size(); ++s) {
      Slot& slot = slots[s];
      if (slot.episode < 0) {
        if (next_episode >= options.episodes) continue;
        slot.episode = next_episode++;
        slot.needs_reset = true;
      }
      SlotCommand command;
      command.slot = s;
      if (slot.needs_reset) {
        EpisodeEvaluation& episode = result.episodes[slot.episode];
        command.kind = SlotCommand::Kind::kReset;
        command.seed = options.seed + static_cast<std::uint64_t>(slot.episode);
        episode = EpisodeEvaluation{};
        episode.seed = command.seed;
      }
      if (command.kind == SlotCommand::Kind::kStep) chosen_on[s] = env.observation(s);
      commands.push_back(command);  // a kStep's action is the actor's choice
    }
    const std::vector<SlotOutcome> outcomes = actor.Act(commands, options.epsilon, rng, picture_of_first_episode);
    for (std::size_t k = 0; k < outcomes.size(); ++k) {
      Slot& slot = slots[commands[k].slot];
      EpisodeEvaluation& episode = result.episodes[slot.episode];
      if (!outcomes[k].ok) {  // lost instance: start this episode again from its seed
        spdlog::warn("evaluation episode {} restarts: {}", slot.episode, outcomes[k].error);
        slot.needs_reset = true;
        continue;
      }
      const bool recording = !options.video_path_stem.empty() && slot.episode == 0;
      if (commands[k].kind == SlotCommand::Kind::kReset) {
        slot.needs_reset = false;
        behaviour.StartEpisode(commands[k].slot);
        if (recording) {
          if (auto scene = env.Scene(commands[k].slot)) {
            video = std::make_unique<EpisodeVideo>(options.video_path_stem);
            video->AddFrame(*scene);
          }
        }
        continue;
      }
      const sim::StepInfo& info = outcomes[k].info;
      behaviour.Chose(commands[k].slot, commands[k].action, chosen_on[commands[k].slot], dense_map);
      behaviour.Stepped(info);
      episode.cubes += info.cubes;
      episode.distance_m += info.distance_m;
      episode.reward += info.reward;
      ++episode.steps;
      episode.curve.push_back({episode.distance_m, episode.cubes});
      if (recording && video) {
        if (auto scene = env.Scene(commands[k].slot)) video->AddFrame(*scene);
      }
      if (info.done || episode.steps >= options.max_steps_per_episode) {
        if (recording && video) result.video = video->Finish();
        spdlog::info("evaluation episode {} (seed {}): {} cubes, {:.2f} m, {} steps", slot.episode, episode.seed,
                     episode.cubes, episode.distance_m, episode.steps);
        slot.episode = -1;
        ++finished;
      }
    }
  }
  double sum = 0, sum_sq = 0, distance = 0, steps = 0;
  for (const auto& e : result.episodes) {
    sum += e.cubes;
    sum_sq += static_cast<double>(e.cubes) * e.cubes;
    distance += e.distance_m;
    steps += e.steps;
  }
  const double n = std::max(1, options.episodes);
  result.mean_cubes = sum / n;
  result.std_cubes = std::sqrt(std::max(0.0, sum_sq / n - result.mean_cubes * result.mean_cubes));
  result.mean_distance_m = distance / n;
  result.mean_steps = steps / n;
  result.behaviour = behaviour.counts();
  return result;
}

std::string EvaluationJson(const EvaluationResult& result) {
  nlohmann::json json;
  std::vector<int> cubes;
  std::vector<double> distances;
  std::vector<int> steps;
  std::vector<std::uint64_t> seeds;
  for (const auto& e : result.episodes) {
    cubes.push_back(e.cubes);
    distances.push_back(e.distance_m);
    steps.push_back(e.steps);
    seeds.push_back(e.seed);
  }
  json["cubes_per_episode"] = cubes;
  json["mean"] = result.mean_cubes;
  json["std"] = result.std_cubes;
  json["distance_m_per_episode"] = distances;
  json["mean_distance_m"] = result.mean_distance_m;
  json["steps_per_episode"] = steps;
  json["mean_steps"] = result.mean_steps;
  json["seeds"] = seeds;
  json["episodes"] = result.episodes.size();
  json["behaviour"] = BehaviourJson(result.behaviour);
  if (result.weights) {
    nlohmann::json tensors = nlohmann::json::array();
    for (const TensorWeightHealth& tensor : result.weights->tensors) {
      tensors.push_back(
          {{"name", tensor.name}, {"weights", tensor.weights}, {"share_near_zero", tensor.share_near_zero}});
    }
    json["weights"] = {{"threshold", result.weights->threshold},
                       {"convolution_weights", result.weights->convolution_weights},
                       {"share_near_zero", result.weights->share_near_zero},
                       {"tensors", tensors}};
  }
  if (!result.video.empty()) json["video"] = result.video;
  return json.dump(2);
}

void WriteCurveCsv(const EvaluationResult& result, const std::string& path) {
  std::ostringstream out;
  out << "episode,step,distance_m,cubes\n";
  for (std::size_t e = 0; e < result.episodes.size(); ++e) {
    out << e << ",0,0,0\n";
    const auto& curve = result.episodes[e].curve;
    for (std::size_t i = 0; i < curve.size(); ++i) {
      out << e << "," << i + 1 << "," << curve[i].distance_m << "," << curve[i].cubes << "\n";
    }
  }
  files::WriteFileAtomically(path, out.str());
}

void WriteCurvePng(const EvaluationResult& result, const std::string& path) {
  const int width = 640, height = 420, left = 60, bottom = 50, top = 20, right = 20;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  double max_distance = 1e-6;
  int max_cubes = 1;
  for (const auto& e : result.episodes) {
    max_distance = std::max(max_distance, e.distance_m);
    max_cubes = std::max(max_cubes, e.cubes);
  }
  auto px = [&](double d, double c) {
    return cv::Point(left + static_cast<int>(d / max_distance * (width - left - right)),
                     height - bottom - static_cast<int>(c / max_cubes * (height - top - bottom)));
  };
  cv::line(image, px(0, 0), px(max_distance, 0), cv::Scalar(0, 0, 0), 1);
  cv::line(image, px(0, 0), px(0, max_cubes), cv::Scalar(0, 0, 0), 1);
  for (const auto& e : result.episodes) {
    cv::Point previous = px(0, 0);
    for (const auto& point : e.curve) {
      const cv::Point p = px(point.distance_m, point.cubes);
      cv::line(image, previous, p, cv::Scalar(200, 120, 40), 1, cv::LINE_AA);
      previous = p;
    }
  }
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  cv::putText(image, "distance travelled (m), max " + std::to_string(max_distance).substr(0, 5), {left, height - 15},
              font, 0.5, cv::Scalar(0, 0, 0));
  cv::putText(image, "cubes", {5, height / 2}, font, 0.5, cv::Scalar(0, 0, 0));
  cv::putText(image, std::to_string(max_cubes), {left - 25, top + 5}, font, 0.45, cv::Scalar(0, 0, 0));
  cv::putText(image, "0", {left - 15, height - bottom}, font, 0.45, cv::Scalar(0, 0, 0));
  char title[96];
  std::snprintf(title, sizeof(title), "cubes vs distance, %zu episodes, mean %.2f +- %.2f", result.episodes.size(),
                result.mean_cubes, result.std_cubes);
  cv::putText(image, title, {left + 10, top + 15}, font, 0.5, cv::Scalar(0, 0, 0));
  pictures::WriteImage(path, image);
}

}  // namespace sam::learner
