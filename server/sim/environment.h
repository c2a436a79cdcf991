// One simulated environment: create from a config, reset with a seed, step with an action,
// read the state. The same object serves the gRPC server, the learner's in-process actors and
// the robot bridge's mirror (through the mirror hooks at the bottom).
//
// Threads: the rule of every environment (environment_interface.h); distinct Environments share
// only the process's EGL display (each owns its Bullet world and its own EGL context).
#pragma once

#include <atomic>

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "server/sim/config.h"
#include "server/sim/environment_interface.h"
#include "server/sim/explicit_scene.h"
#include "server/sim/geometry.h"

namespace sam::sim {

struct CubeStepOutcome;  // rewards.h

// An action index outside [0, num_actions).
class InvalidActionError : public std::out_of_range {
 public:
  using std::out_of_range::out_of_range;
};

// Step or Reset stopped at a safe point (between two physics steps) because the flag given to
// Environment::SetAbandonFlag was raised, e.g. by a server that must shut down within its bound.
// The episode is over: Reset before the next Step.
class StepAbandonedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Step before the first Reset or after the episode ended; a mirror hook with a bad cube index.
class EpisodeStateError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// What an action would do, computed without moving anything (for the robot bridge and tools).
struct ActionPlan {
  Vec2 blade_target_m;            // where the blade should end up, clamped to the room
  std::vector<Vec2> waypoints_m;  // robot-origin waypoints, the first is the current position
  bool backs_up_to_last_waypoint = false;
  bool straight_line = false;  // true when no shortest path was needed
};

// Milliseconds spent in each part of the last Step (or Reset).
struct StepTimings {
  double total_ms = 0.0;
  double physics_ms = 0.0;
  double render_ms = 0.0;
  double mapping_ms = 0.0;
  double paths_ms = 0.0;
  int renders = 0;
};

class Environment : public EnvironmentInterface {
 public:
  // Throws ConfigError for an impossible config.
  explicit Environment(const EnvConfig& config);
  ~Environment() override;
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;

  const EnvConfig& config() const;
  const EnvSpec& spec() const override;

  // Starts a new episode with a new layout drawn from the environment's generator. With a seed,
  // the generator is reseeded first, so Reset(s) gives the same episode whatever came before.
  const Observation& Reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  // Starts an episode in `scene` instead of a drawn room: bodies are placed at rest where the
  // scene puts them, without settling (a recorded or measured scene is already still). The
  // generator is left as it is. Throws ConfigError when the scene does not fit the config.
  const Observation& ResetToScene(const ExplicitScene& scene);

  // Throws InvalidActionError for an action outside [0, num_actions) and EpisodeStateError before
  // the first Reset or after the episode ended; the environment is unchanged in both cases.
  // The result is the environment's own (its observation() and last_info()), valid until the
  // next Reset, ResetToScene, Step or mirror hook that updates the maps.
  const StepResult& Step(int action) override;

  // While `*flag` is true, Reset and Step throw StepAbandonedError at their next physics step.
  // The flag may be raised from any thread; it must outlive the environment (null = none).
  void SetAbandonFlag(const std::atomic<bool>* flag);

  const Observation& observation() const;
  bool episode_active() const;   // reset and not done
  bool episode_started() const;  // reset at least once (a scene exists)
  const StepInfo& last_info() const;
  const StepTimings& last_timings() const;
  std::optional<SceneSnapshot> Scene() const override;  // always a scene; before the first Reset, the room alone

  // --- Mirror hooks (robot bridge). Poses are in the room frame. -----------------------------
  int num_cubes() const;  // cubes created at reset, removed ones included
  void SetRobotPose(const Pose2& pose);
  void SetCubePose(int cube_index, const Pose2& pose);  // throws EpisodeStateError on a bad index
  void RemoveCube(int cube_index);
  // Renders the camera from the current poses and updates the maps and the observation.
  const Observation& UpdateMapsFromCurrentPoses();
  // For a world that stands in for a real one (the robot bridge's fake world): drives the robot
  // at the given velocities for `duration_s` (whole physics steps, at least one) under physics,
  // with the same 10 N drive as an action, so walls stop it and cubes are pushed; then lets
  // nothing settle and updates no map. Throws std::invalid_argument for a non-finite value or a
  // duration outside (0, 10] s, EpisodeStateError before the first Reset.
  void DriveRobotWithVelocity(double forward_m_per_s, double turn_rad_per_s, double duration_s);
  // The target and waypoints `action` would use from the current state; moves nothing.
  ActionPlan PlanAction(int action) const;
  // The distance partial rewards measure from cube `cube_index` to the receptacle
  // (CubeDistanceToReceptacle_m), over the current configuration space. Throws EpisodeStateError
  // on a bad index.
  double PartialRewardDistance_m(int cube_index);
  // A real step's cube bookkeeping, Step's own (StepCubeRewards, rewards.h): StartCubeRewards
  // measures the cubes in play as the step starts; FinishCubeRewards, once the step's poses are
  // set and before UpdateMapsFromCurrentPoses, scores them over the same configuration space, with
  // `delivered` (cube indices) the cubes the station saw delivered. Neither removes a cube.
  // Throw EpisodeStateError before the first Reset.
  void StartCubeRewards();
  CubeStepOutcome FinishCubeRewards(const std::set<int>& delivered);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sam::sim
