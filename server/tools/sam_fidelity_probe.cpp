// Our side of the fidelity comparison with the authors' environment (scripts/fidelity/): writes
// one JSON line per action with the fields of scripts/fidelity/fidelity_records.py.
//   sam_fidelity_probe random --env SmallEmpty --n 3000 --seed 0 [--episode-actions K] [--set key=value] > steps.jsonl
//       uniformly random actions with the room's paper config (an episode that ends is reset)
//   sam_fidelity_probe cases --cases cases.jsonl [--straight] [--free-run | --keep-world] [--set key=value] >
//   results.jsonl
//       each input line {"env", "scene" (explicit_scene.h's JSON), "action", ...} is played from
//       exactly that scene; the input's other fields are passed through
//   sam_fidelity_probe task --cases task_input.jsonl --states states.f32 [--set key=value] > results.jsonl
//       the state and reward side by side (scripts/fidelity/compare_task.py): each input line is a
//       step of the authors' (authors_env.py task, its scene in explicit_scene.h's JSON); from the
//       scene loaded with a new map (one view), the state, every cube's partial-reward distance and
//       the step of the same action; then, from the scene again, our reward and state at the
//       authors' poses: the cubes' distances at their final poses, and their step's views replayed
//       (SetRobotPose, SetCubePose, RemoveCube, UpdateMapsFromCurrentPoses). The states are
//       appended to --states (float32, channels x 96 x 96), the records give their byte offsets
//   --paced (random and cases): actions only as stdin grants them, for scripts/fidelity/interleave.py,
//       which alternates us with the authors' environment so that both meet the machine's same
//       spells: an empty line on stdout says "waiting" (after the set-up, and when a grant is used
//       up); each line of stdin grants that many actions; the end of stdin ends the run
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "server/cli/exit_codes.h"
#include "server/sim/config.h"
#include "server/sim/environment.h"
#include "server/sim/explicit_scene.h"
#include "server/sim/geometry.h"
#include "server/sim/layout.h"
#include "server/sim/rewards.h"
#include "server/sim/step_bookkeeping.h"
#include "server/sim/text_values.h"

namespace {

using Json = nlohmann::json;
using sam::sim::Environment;

// The CPU of every thread of the process, as the authors' side measures with time.process_time: the
// camera's llvmpipe rasterizes on threads of its own.
double ProcessCpuMs() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return now.tv_sec * 1e3 + now.tv_nsec / 1e6;
}

// Steps once and describes the step as fidelity_records.py's STEP_FIELDS.
Json StepRecord(Environment& env, int action) {
  const sam::sim::SceneSnapshot before = *env.Scene();
  const double cpu_start_ms = ProcessCpuMs();
  const auto wall_start = std::chrono::steady_clock::now();
  const sam::sim::StepResult& result = env.Step(action);
  const double wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start).count();
  const double cpu_ms = ProcessCpuMs() - cpu_start_ms;
  const sam::sim::SceneSnapshot after = *env.Scene();
  double displacement_m = 0.0;
  Json cubes_after = Json::array();
  for (std::size_t c = 0; c < after.cubes.size(); ++c) {
    if (after.cubes[c].removed) continue;
    const sam::sim::Pose2& pose = after.cubes[c].pose;
    cubes_after.push_back({static_cast<int>(c), pose.x_m, pose.y_m, after.cubes[c].z_m, pose.heading_rad});
    if (!before.cubes[c].removed)
      displacement_m += sam::sim::Distance(before.cubes[c].pose.position(), pose.position());
  }
  const sam::sim::StepInfo& info = result.info;
  const sam::sim::StepTimings& timings = env.last_timings();
  return Json{{"action", action},
              {"collision", info.collision},
              {"distance_m", info.distance_m},
              {"physics_steps", info.physics_steps},
              {"cube_displacement_m", displacement_m},
              {"cubes", info.cubes},
              {"nonmovement", info.nonmovement},
              {"reward", info.reward},
              {"done", info.done},
              {"step_ms", wall_ms},
              {"step_cpu_ms", cpu_ms},
              {"phase_ms",
               {{"physics", timings.physics_ms},
                {"render", timings.render_ms},
                {"mapping", timings.mapping_ms},
                {"paths", timings.paths_ms}}},
              {"robot_after", {after.robot.x_m, after.robot.y_m, after.robot.heading_rad}},
              {"cubes_after", cubes_after}};
}

// The run's side of scripts/fidelity/interleave.py's protocol (the file header says it).
class StdinPacer {
 public:
  explicit StdinPacer(bool paced) : paced_(paced) {}

  // Called before each action: true to play it, false when stdin has ended (no more grants).
  bool Grant() {
    if (!paced_) return true;
    if (granted_ == 0) {
      std::cout << '\n' << std::flush;
      std::string line;
      if (!std::getline(std::cin, line)) return false;
      granted_ = ParseGrant(line);
    }
    --granted_;
    return true;
  }

 private:
  static long ParseGrant(const std::string& line) {
    long count = 0;
    const char* end = line.data() + line.size();
    const auto [rest, error] = std::from_chars(line.data(), end, count);
    if (error != std::errc() || rest != end || count < 1) {
      throw std::invalid_argument("--paced: stdin line '" + line +
                                  "' is not a grant; each line is a count of actions, 1 or more");
    }
    return count;
  }

  bool paced_;
  long granted_ = 0;
};

using KeyValues = std::vector<std::string>;

// The preset with --straight and each --set key=value applied, in order.
sam::sim::EnvConfig ProbeConfig(const std::string& env_name, bool straight, const KeyValues& overrides) {
  sam::sim::EnvConfig config = sam::sim::PresetConfig(env_name);
  if (straight) config.use_shortest_path_movement = false;
  for (const std::string& key_value : overrides) {
    const std::optional<sam::sim::KeyValueText> split = sam::sim::SplitKeyValueText(key_value);
    if (!split) {
      throw std::invalid_argument("--set '" + key_value + "': expected key=value (keys: sam_learner --list-keys)");
    }
    sam::sim::SetConfigValue(config, split->key, split->value);
  }
  sam::sim::ValidateConfig(config);
  return config;
}

// episode_actions > 0 resets after that many actions as well as when an episode ends.
int RunRandom(const std::string& env_name, int n, std::uint64_t seed, int episode_actions,
              const sam::sim::EnvConfig& config, StdinPacer& pacer) {
  Environment env(config);
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<int> random_action(0, env.spec().num_actions - 1);
  env.Reset(seed);
  int episode = 0, in_episode = 0;
  for (int s = 0; s < n && pacer.Grant(); ++s) {
    Json record = StepRecord(env, random_action(random));
    record["env"] = env_name;
    record["episode"] = episode;
    std::cout << record.dump() << '\n';
    if (record["done"].get<bool>() || ++in_episode == episode_actions) {
      env.Reset();
      ++episode;
      in_episode = 0;
    }
  }
  return sam::cli::kExitSuccess;
}

// How a case's scene is set up before its action.
enum class SceneSetup {
  kLoadEveryCase,  // a new world from every case's scene
  kFreeRun,        // only each layout's first scene; its later actions follow on from our own play
  kKeepWorld,      // one world a layout: later cases move its bodies to their scene's poses
};

// A case's cube ids ("cube_ids": the authors' index of each cube of its scene, in order).
std::vector<int> CubeIdsOf(const Json& input, const std::string& where) {
  const std::size_t num_cubes = input["scene"].contains("cubes") ? input["scene"]["cubes"].size() : 0;
  if (!input.contains("cube_ids") || !input["cube_ids"].is_array() || input["cube_ids"].size() != num_cubes) {
    throw std::invalid_argument(where + ": --keep-world needs \"cube_ids\", one integer per cube of the scene (" +
                                std::to_string(num_cubes) + ")");
  }
  std::vector<int> ids;
  for (const Json& id : input["cube_ids"]) {
    if (!id.is_number_integer()) throw std::invalid_argument(where + ": \"cube_ids\" holds a non-integer " + id.dump());
    if (std::find(ids.begin(), ids.end(), id.get<int>()) != ids.end()) {
      throw std::invalid_argument(where + ": \"cube_ids\" names cube " + id.dump() + " twice");
    }
    ids.push_back(id.get<int>());
  }
  return ids;
}

// The bodies of a loaded world put at a later scene's poses, as the authors' replay places them
// (authors_env.py place_scene): the robot and the drive's aim at its pose, at rest; every cube of
// the scene at its pose, resting on the floor; every other cube removed. The contact points of the
// step before stay, with their warm-started impulses. `loaded_ids` are the cube ids of the scene
// the world was loaded from, in our cube order. False when the scene has a cube the world lacks.
bool PlaceScene(Environment& env, const sam::sim::ExplicitScene& scene, const std::vector<int>& ids,
                const std::vector<int>& loaded_ids) {
  std::map<int, sam::sim::Pose2> pose_of_id;
  for (std::size_t k = 0; k < ids.size(); ++k) pose_of_id[ids[k]] = scene.cubes[k];
  for (int id : ids) {
    if (std::find(loaded_ids.begin(), loaded_ids.end(), id) == loaded_ids.end()) return false;
  }
  env.SetRobotPose(scene.robot);
  for (std::size_t index = 0; index < loaded_ids.size(); ++index) {
    const auto pose = pose_of_id.find(loaded_ids[index]);
    if (pose != pose_of_id.end()) {
      env.SetCubePose(static_cast<int>(index), pose->second);
    } else {
      env.RemoveCube(static_cast<int>(index));
    }
  }
  return true;
}

// One line of a cases file; `where` names the file and line.
Json ParseCaseLine(const std::string& line, const std::string& where) {
  try {
    return Json::parse(line);
  } catch (const Json::parse_error& error) {
    throw std::invalid_argument(where + " is not JSON: " + error.what());
  }
}

int RunCases(const std::string& cases_path, bool straight, const KeyValues& overrides, SceneSetup setup,
             StdinPacer& pacer) {
  std::ifstream cases(cases_path);
  if (!cases) throw std::invalid_argument("cannot read --cases " + cases_path);
  std::map<std::string, std::unique_ptr<Environment>> envs;
  std::map<std::string, Json> loaded_layout;                // env -> the "layout" its world was loaded for
  std::map<std::string, std::vector<int>> loaded_cube_ids;  // env -> that scene's cube ids
  std::string line;
  int line_number = 0;
  while (std::getline(cases, line)) {
    ++line_number;
    if (line.empty()) continue;
    if (!pacer.Grant()) break;
    const std::string where = cases_path + ":" + std::to_string(line_number);
    const Json input = ParseCaseLine(line, where);
    if (!input.contains("env") || !input["env"].is_string() || !input.contains("scene") || !input.contains("action") ||
        !input["action"].is_number_integer()) {
      throw std::invalid_argument(where + " needs \"env\" (a preset), \"scene\" and \"action\"");
    }
    const std::string env_name = input["env"].get<std::string>();
    auto& env = envs[env_name];
    if (!env) env = std::make_unique<Environment>(ProbeConfig(env_name, straight, overrides));
    const bool first_of_layout = !input.contains("index") || input["index"] == 0;
    const Json layout = input.contains("layout") ? input["layout"] : Json();
    const bool same_layout = !first_of_layout && loaded_layout.contains(env_name) && loaded_layout[env_name] == layout;
    const sam::sim::ExplicitScene scene = sam::sim::ParseExplicitScene(input["scene"].dump());
    const std::vector<int> cube_ids = setup == SceneSetup::kKeepWorld ? CubeIdsOf(input, where) : std::vector<int>{};
    bool ready = false;
    if (setup == SceneSetup::kFreeRun) {
      ready = same_layout && env->episode_active();
    } else if (setup == SceneSetup::kKeepWorld && same_layout && env->episode_active()) {
      ready = PlaceScene(*env, scene, cube_ids, loaded_cube_ids[env_name]);
    }
    if (!ready) {
      env->ResetToScene(scene);
      loaded_layout[env_name] = layout;
      loaded_cube_ids[env_name] = cube_ids;
    }
    const int action = input["action"].get<int>();
    if (action < 0 || action >= env->spec().num_actions) {
      throw std::invalid_argument(where + ": action " + std::to_string(action) + " is outside [0, " +
                                  std::to_string(env->spec().num_actions) + ")");
    }
    Json record = StepRecord(*env, action);
    for (const auto& [key, value] : input.items()) {
      if (key != "scene" && !record.contains(key)) record[key] = value;
    }
    std::cout << record.dump() << '\n';
  }
  return sam::cli::kExitSuccess;
}

// Appends the observation (float32, channel-major) to `states`; returns its offset in bytes.
std::int64_t WriteState(std::ofstream& states, const sam::sim::Observation& observation) {
  const std::int64_t offset = states.tellp();
  states.write(reinterpret_cast<const char*>(observation.data.data()),
               static_cast<std::streamsize>(observation.data.size() * sizeof(float)));
  if (!states) throw std::runtime_error("--states: write failed at byte " + std::to_string(offset));
  return offset;
}

// The position in the loaded scene of the authors' cube `id` ("cube_ids").
int OurCubeIndex(const std::map<int, int>& index_of_id, const Json& id, const std::string& where) {
  const auto found = index_of_id.find(id.get<int>());
  if (found == index_of_id.end()) {
    throw std::invalid_argument(where + ": cube " + id.dump() + " is not in the case's scene (\"cube_ids\")");
  }
  return found->second;
}

// The bodies at one of the authors' views: the robot where their camera was, each listed cube
// ([id, x, y, z, yaw, ...]) at its pose, every other cube of the loaded scene removed.
void PlaceView(Environment& env, const Json& view, const std::map<int, int>& index_of_id, const std::string& where) {
  const Json& robot = view.at("robot");
  env.SetRobotPose({robot.at(0).get<double>(), robot.at(1).get<double>(), robot.at(2).get<double>()});
  std::set<int> placed;
  for (const Json& cube : view.at("cubes")) {
    const int index = OurCubeIndex(index_of_id, cube.at(0), where);
    env.SetCubePose(index, {cube.at(1).get<double>(), cube.at(2).get<double>(), cube.at(4).get<double>()});
    placed.insert(index);
  }
  for (const auto& [id, index] : index_of_id) {
    if (!placed.contains(index)) env.RemoveCube(index);
  }
}

// Our cube rewards and bookkeeping from the authors' step (its poses and flags): the partial
// rewards from our distances before (at the scene, `distances_before_m` by our cube index) and
// after (at their final poses, over the same one-view map), delivered and out-of-play cubes by our
// tests, the penalties by our rule from their collision flag, completed distance and turn.
// Leaves the cubes at their final poses; fills `distances_after` (by their id).
sam::sim::StepInfo RewardAtAuthorsPoses(Environment& env, const Json& input,
                                        const std::vector<double>& distances_before_m,
                                        const std::map<int, int>& index_of_id, const std::string& where,
                                        Json& distances_after) {
  const sam::sim::EnvConfig& config = env.config();
  const Json& final_cubes = input.at("cubes_final");
  for (const Json& cube : final_cubes) {
    env.SetCubePose(OurCubeIndex(index_of_id, cube.at(0), where),
                    {cube.at(1).get<double>(), cube.at(2).get<double>(), cube.at(4).get<double>()});
  }
  sam::sim::StepEnd end;
  sam::sim::StepInfo info;
  for (const Json& cube : final_cubes) {
    if (sam::sim::CubeOutOfPlay(cube.at(3).get<double>())) continue;
    const int index = OurCubeIndex(index_of_id, cube.at(0), where);
    const double distance_m = env.PartialRewardDistance_m(index);
    distances_after[std::to_string(cube.at(0).get<int>())] = distance_m;
    end.cube_reward +=
        config.partial_rewards_scale * (distances_before_m[static_cast<std::size_t>(index)] - distance_m);
  }
  for (const Json& cube : final_cubes) {
    if (sam::sim::CubeOutOfPlay(cube.at(3).get<double>())) continue;
    if (sam::sim::CubeInReceptacle({cube.at(1).get<double>(), cube.at(2).get<double>()}, config.room_length,
                                   config.room_width)) {
      end.cube_reward += 1.0;
      ++info.cubes;
    }
  }
  end.completed_segments_m = input.at("authors_completed_distance_m").get<double>();
  end.distance_m = end.completed_segments_m;
  end.turn_rad = input.at("authors_turn_rad").get<double>();
  end.remaining_cubes = static_cast<int>(input.at("cubes_after_count").get<int>());
  info.collision = input.at("authors_collision").get<bool>();
  int inactivity = 0;
  sam::sim::FinishStepInfo(config, sam::sim::StepInfo{}, end, inactivity, info);
  return info;
}

int RunTask(const std::string& cases_path, const std::string& states_path, const KeyValues& overrides) {
  std::ifstream cases(cases_path);
  if (!cases) throw std::invalid_argument("cannot read --cases " + cases_path);
  std::ofstream states(states_path, std::ios::binary | std::ios::trunc);
  if (!states) throw std::invalid_argument("cannot write --states " + states_path);
  std::map<std::string, std::unique_ptr<Environment>> envs;
  std::string line;
  int line_number = 0;
  while (std::getline(cases, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::string where = cases_path + ":" + std::to_string(line_number);
    const Json input = ParseCaseLine(line, where);
    for (const char* field : {"env", "scene", "action", "cube_ids", "views", "cubes_final", "authors_collision",
                              "authors_completed_distance_m", "authors_turn_rad", "cubes_after_count"}) {
      if (!input.contains(field)) throw std::invalid_argument(where + " lacks \"" + field + "\"");
    }
    const std::string env_name = input["env"].get<std::string>();
    auto& env = envs[env_name];
    if (!env) env = std::make_unique<Environment>(ProbeConfig(env_name, false, overrides));
    const sam::sim::ExplicitScene scene = sam::sim::ParseExplicitScene(input["scene"].dump());
    const std::vector<int> ids = CubeIdsOf(input, where);
    std::map<int, int> index_of_id;
    for (std::size_t k = 0; k < ids.size(); ++k) index_of_id[ids[k]] = static_cast<int>(k);
    const int action = input["action"].get<int>();
    if (action < 0 || action >= env->spec().num_actions) {
      throw std::invalid_argument(where + ": action " + std::to_string(action) + " is outside [0, " +
                                  std::to_string(env->spec().num_actions) + ")");
    }

    // The scene with a new map (one view), and the same action from it.
    env->ResetToScene(scene);
    const std::int64_t state_before_offset = WriteState(states, env->observation());
    std::vector<double> distances_before_m(ids.size());
    Json distances_before = Json::object();
    for (std::size_t k = 0; k < ids.size(); ++k) {
      distances_before_m[k] = env->PartialRewardDistance_m(static_cast<int>(k));
      distances_before[std::to_string(ids[k])] = distances_before_m[k];
    }
    Json record = StepRecord(*env, action);
    record["state_before_offset"] = state_before_offset;
    record["state_after_offset"] = WriteState(states, env->observation());
    record["ministeps"] = env->last_info().ministeps;
    record["cube_distances_before_m"] = distances_before;

    // Our reward and state at the authors' poses, from the same scene.
    env->ResetToScene(scene);
    Json distances_after = Json::object();
    const sam::sim::StepInfo at_authors =
        RewardAtAuthorsPoses(*env, input, distances_before_m, index_of_id, where, distances_after);
    for (const Json& view : input["views"]) {
      PlaceView(*env, view, index_of_id, where);
      env->UpdateMapsFromCurrentPoses();
    }
    record["at_authors_poses"] = {{"reward", at_authors.reward},
                                  {"cubes", at_authors.cubes},
                                  {"nonmovement", at_authors.nonmovement},
                                  {"ministeps", at_authors.ministeps},
                                  {"cube_distances_after_m", distances_after},
                                  {"state_after_offset", WriteState(states, env->observation())}};
    record["channels"] = env->spec().channel_names;
    for (const char* field : {"env", "layout", "index"}) {
      if (input.contains(field)) record[field] = input[field];
    }
    std::cout << record.dump() << '\n';
  }
  return sam::cli::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sam_fidelity_probe: per-action records of our simulation for scripts/fidelity"};
  app.require_subcommand(1);
  std::string env_name = "SmallEmpty";
  int n = 3000;
  std::uint64_t seed = 0;
  auto* random = app.add_subcommand("random", "uniformly random actions with the room's paper config");
  random->add_option("--env", env_name, "environment preset")->check(CLI::IsMember(sam::sim::PresetNames()));
  random->add_option("--n", n, "actions")->check(CLI::PositiveNumber);
  random->add_option("--seed", seed, "seed of the layouts and of the actions");
  std::string cases_path;
  bool straight = false;
  random->add_flag("--straight", straight, "straight-line movement (no shortest paths)");
  int episode_actions = 0;
  random
      ->add_option("--episode-actions", episode_actions,
                   "reset after this many actions (0: when the episode ends); many short episodes measure what "
                   "follows a start")
      ->check(CLI::NonNegativeNumber);
  auto* cases = app.add_subcommand("cases", "replay each case's action from its scene");
  cases->add_option("--cases", cases_path, "JSON lines with env, scene and action")->required();
  cases->add_flag("--straight", straight, "straight-line movement (no shortest paths), as the cases were recorded");
  bool free_run = false;
  auto* free_run_flag =
      cases->add_flag("--free-run", free_run, "set only each layout's first scene, then play its actions in sequence");
  bool keep_world = false;
  cases
      ->add_flag("--keep-world", keep_world,
                 "one world a layout, as the authors' replay: a later case moves its bodies to the case's poses "
                 "(needs \"cube_ids\") instead of loading a new world")
      ->excludes(free_run_flag);
  auto* task =
      app.add_subcommand("task",
                         "the state and reward of each of the authors' task steps, from its scene and at its poses");
  std::string task_cases_path;
  std::string states_path;
  task->add_option("--cases", task_cases_path, "JSON lines written by scripts/fidelity/compare_task.py")->required();
  task->add_option("--states", states_path, "file the states are written to (float32)")->required();
  KeyValues overrides;
  bool paced = false;
  task->add_option("--set", overrides, "key=value change to the preset (repeatable)");
  for (CLI::App* command : {random, cases}) {
    command->add_option("--set", overrides, "key=value change to the preset (repeatable)");
    command->add_flag("--paced", paced,
                      "play actions only as stdin grants them (a count a line; an empty line out says waiting), "
                      "for scripts/fidelity/interleave.py");
  }
  if (const auto exit_code = sam::cli::ParseFlags(app, argc, argv)) return *exit_code;
  try {
    StdinPacer pacer(paced);
    if (task->parsed()) return RunTask(task_cases_path, states_path, overrides);
    return random->parsed()
               ? RunRandom(env_name, n, seed, episode_actions, ProbeConfig(env_name, straight, overrides), pacer)
               : RunCases(cases_path, straight, overrides,
                          free_run     ? SceneSetup::kFreeRun
                          : keep_world ? SceneSetup::kKeepWorld
                                       : SceneSetup::kLoadEveryCase,
                          pacer);
  } catch (const std::exception& error) {
    std::cerr << "sam_fidelity_probe: " << error.what() << "\n";
    return sam::cli::ExitCodeFor(error);
  }
}
