// The plain types every environment speaks (observation, spec, step result) and the one
// abstract environment the simulation, the remote client and the robot bridge implement:
// spec, reset, step, and the scene where it knows one. Kept apart from environment.h so a user of the contract need not
// see the simulation.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "server/sim/geometry.h"

namespace sam::sim {

// State tensor, float32 in C-H-W order.
struct Observation {
  int channels = 0;
  int height = 0;
  int width = 0;
  std::vector<float> data;

  float at(int channel, int row, int col) const {
    return data[(static_cast<std::size_t>(channel) * height + row) * width + col];
  }
};

enum class ActionKind { kSpatialMap, kSteeringCommands };

// Everything a client needs to know about an environment's observations and actions.
struct EnvSpec {
  int channels = 0;
  int height = 0;
  int width = 0;
  std::vector<std::string> channel_names;  // in channel order
  int num_actions = 0;
  ActionKind action_kind = ActionKind::kSpatialMap;
};

struct StepInfo {
  double reward = 0.0;
  bool done = false;
  bool truncated = false;     // ended by the inactivity cutoff, not by clearing every cube
  double ministeps = 0.0;     // completed segments / ministep_size (the authors'); discount 0.99^ministeps
  double distance_m = 0.0;    // whole path driven this step, including before a collision
  int cubes = 0;              // delivered this step
  int cubes_out_of_play = 0;  // knocked out of play this step (no reward)
  int cumulative_cubes = 0;
  double cumulative_distance_m = 0.0;
  double cumulative_reward = 0.0;
  bool collision = false;
  bool nonmovement = false;
  int inactivity = 0;     // steps in a row without a delivered cube
  int physics_steps = 0;  // physics steps this action took, settling included
  int steps = 0;          // steps taken this episode, this one included
};

// The true scene from above, for pictures, videos and tests.
struct ObstacleFootprint {
  std::vector<Vec2> polygon_m;  // convex outline seen from above, counter-clockwise
};
struct CubeState {
  Pose2 pose;
  double z_m = 0.0;
  bool removed = false;
};
struct SceneSnapshot {
  double room_length_m = 0.0;
  double room_width_m = 0.0;
  Vec2 receptacle_center_m;
  double receptacle_width_m = 0.0;
  Pose2 robot;
  std::vector<CubeState> cubes;
  std::vector<ObstacleFootprint> obstacles;  // walls, corner fillets, columns, divider
};

struct StepResult {
  Observation observation;  // also returned when the step ends the episode
  StepInfo info;
};

// Threads: an environment is used by one thread at a time, and that may be any thread (nothing
// in it is tied to the thread that made it; docs/ARCHITECTURE.md, "Threads"). Distinct
// environments may run in parallel.
class EnvironmentInterface {
 public:
  virtual ~EnvironmentInterface() = default;

  virtual const EnvSpec& spec() const = 0;
  // Both return the environment's own buffers, not copies: a result stays valid, and unchanged,
  // until the next Reset or Step on the same environment (copy what must outlive that). The
  // 147 KB observation is the step's hot data, so no layer copies it on the way through.
  //
  // Starts a new episode; an implementation that cannot choose its layout (a real room) ignores
  // the seed and says so.
  virtual const Observation& Reset(std::optional<std::uint64_t> seed = std::nullopt) = 0;
  // Throws InvalidActionError (environment.h) for an action outside [0, num_actions).
  virtual const StepResult& Step(int action) = 0;
  // The scene from above where the implementation knows it (a simulation; a mirror of a real
  // room; a remote instance, asked over the wire); nullopt where it has none to give: by
  // default, and for a hosted instance before its first Reset.
  virtual std::optional<SceneSnapshot> Scene() const { return std::nullopt; }
};

}  // namespace sam::sim
