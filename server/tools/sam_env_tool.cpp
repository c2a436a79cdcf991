// Runs one environment with random, scripted or all-forward actions; per step writes a picture
// of the state channels (action marked) and one of the true scene with the path so far, and
// prints one line (reward, cubes, distance, collision).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "server/cli/exit_codes.h"
#include "server/pictures/pictures.h"
#include "server/sim/environment.h"

namespace {

std::vector<int> ParseActions(const std::string& text) {
  std::vector<int> actions;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    try {
      std::size_t used = 0;
      actions.push_back(std::stoi(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::invalid_argument("--actions: '" + item + "' is not an integer action index");
    }
  }
  return actions;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sam_env_tool: run an environment and write pictures of every step"};
  std::string env_name = "SmallEmpty", out_dir = "out/env_tool", actions_text;
  std::uint64_t seed = 0;
  int steps = 20;
  bool forward = false;
  app.add_option("--env", env_name, "environment preset")->check(CLI::IsMember(sam::sim::PresetNames()));
  app.add_option("--seed", seed, "seed of the layout (and of the random actions)");
  app.add_option("--steps", steps, "maximum number of steps")->check(CLI::PositiveNumber);
  app.add_option("--out", out_dir, "folder for the pictures");
  app.add_option("--actions", actions_text, "scripted action indices, comma separated (default: random)");
  app.add_flag("--forward", forward, "always drive 0.25 m straight ahead");
  if (const auto exit_code = sam::cli::ParseFlags(app, argc, argv)) return *exit_code;

  try {
    const std::vector<int> scripted = actions_text.empty() ? std::vector<int>{} : ParseActions(actions_text);
    sam::sim::Environment env(sam::sim::PresetConfig(env_name));
    const sam::sim::EnvSpec& spec = env.spec();
    std::filesystem::create_directories(out_dir);
    std::mt19937_64 random(seed);
    std::uniform_int_distribution<int> random_action(0, spec.num_actions - 1);
    const int forward_action =
        spec.action_kind == sam::sim::ActionKind::kSpatialMap ? 24 * spec.width + spec.width / 2 : spec.num_actions / 4;

    sam::sim::Observation observation = env.Reset(seed);
    std::vector<sam::sim::Vec2> path = {env.Scene()->robot.position()};
    const int total = scripted.empty() ? steps : std::min<int>(steps, static_cast<int>(scripted.size()));
    for (int step = 0; step < total; ++step) {
      const int action = !scripted.empty() ? scripted[step] : forward ? forward_action : random_action(random);
      std::optional<sam::pictures::ActionPixel> pixel;
      if (spec.action_kind == sam::sim::ActionKind::kSpatialMap && action >= 0 && action < spec.num_actions) {
        pixel = sam::pictures::ActionPixel{action / spec.width, action % spec.width};
      }
      char name[64];
      std::snprintf(name, sizeof(name), "/step%04d_state.png", step);
      sam::pictures::WriteImage(out_dir + name, sam::pictures::StatePicture(observation, spec.channel_names, pixel));

      // The planned waypoints are the path the robot drives (up to a collision).
      if (action >= 0 && action < spec.num_actions) {
        const auto waypoints = env.PlanAction(action).waypoints_m;
        path.insert(path.end(), waypoints.begin() + 1, waypoints.end() - 1);
      }
      const sam::sim::StepResult& result = env.Step(action);
      const auto& info = result.info;
      path.push_back(env.Scene()->robot.position());
      std::snprintf(name, sizeof(name), "/step%04d_scene.png", step);
      sam::pictures::WriteImage(out_dir + name, sam::pictures::ScenePicture(*env.Scene(), path));
      std::printf(
          "step %3d action %5d reward %+7.3f cubes %d (episode %d) distance %.3f m collision %d physics_steps %d%s\n",
          step, action, info.reward, info.cubes, info.cumulative_cubes, info.distance_m, info.collision ? 1 : 0,
          info.physics_steps, info.done ? (info.truncated ? " done (inactivity)" : " done (all cubes)") : "");
      observation = result.observation;
      if (info.done) break;
    }
    std::printf("pictures in %s\n", out_dir.c_str());
  } catch (const sam::sim::InvalidActionError& error) {  // an --actions index outside the action space
    std::cerr << "sam_env_tool: " << error.what() << "\n";
    return sam::cli::kExitBadInput;
  } catch (const std::exception& error) {
    std::cerr << "sam_env_tool: " << error.what() << "\n";
    return sam::cli::ExitCodeFor(error);
  }
  return 0;
}
