// Rewards: cubes knocked out of play, the partial reward distance of a cube to the
// receptacle (shortest path over the step's starting configuration space, or Euclidean).
#pragma once

#include <optional>
#include <set>
#include <vector>

#include "server/sim/config.h"
#include "server/sim/configuration_space.h"
#include "server/sim/geometry.h"
#include "server/sim/shortest_path_field.h"

namespace sam::sim {

// A cube above the wall top or sunk below a quarter of its size leaves play without reward.
bool CubeOutOfPlay(double cube_z_m);

// Distance from a cube to the receptacle for partial rewards, as the authors measure it. With
// shortest-path partial rewards: the length of the simplified grid shortest path over `cspace`
// (waypoints in line of sight dropped) with its end points replaced by the cube's and the
// receptacle's exact positions, so in open space it is the straight line; the straight line too
// when the cube's (snapped) pixel cannot reach the receptacle. `cspace` and `receptacle_field`
// (from the receptacle's snapped pixel over `cspace`) are those of the step's start. Otherwise
// the straight line.
double CubeDistanceToReceptacle_m(const EnvConfig& config, Vec2 cube, Vec2 receptacle, const ConfigurationSpace* cspace,
                                  const ShortestPathField* receptacle_field);

// A cube still in play: its index in the world, where it is on the floor, and its height.
struct CubeInPlay {
  int index = 0;
  Vec2 position_m;
  double z_m = 0.0;
};

// What the cubes earned in one step, and which of them leave play (the caller removes them).
struct CubeStepOutcome {
  double reward = 0.0;           // partial rewards, then +1 per delivered cube
  std::vector<int> out_of_play;  // knocked out of play: no reward, not even a partial one
  std::vector<int> delivered;    // in the receptacle
};

// The cube bookkeeping of one simulated step: Start measures every cube's partial-reward
// distance before anything moves, Finish measures them again after the physics and scores the
// step. Both distances are over the configuration space of the step's start, which the step's
// own views grow; the copy that needs is taken only when the space actually changes
// (BeforeConfigurationSpaceChanges), into storage kept from step to step.
class StepCubeRewards {
 public:
  StepCubeRewards(const EnvConfig& config, Vec2 receptacle_m);

  // `cubes` are those in play. With shortest-path partial rewards, `receptacle_field` must be
  // up to date with `cspace`, and stay as it is until Finish.
  void Start(const std::vector<CubeInPlay>& cubes, const ConfigurationSpace& cspace,
             const ShortestPathField& receptacle_field);
  // Call with the configuration space about to change, while a step is measured.
  void BeforeConfigurationSpaceChanges(const ConfigurationSpace& cspace);
  // `cubes` are those in play before any is removed, the same indices Start saw or fewer.
  CubeStepOutcome Finish(const std::vector<CubeInPlay>& cubes, const ConfigurationSpace& cspace,
                         const ShortestPathField& receptacle_field);
  // The same, with the delivered cubes (by index) decided by the caller rather than by the
  // receptacle's bounds: a real station's are those its camera saw in the receptacle.
  CubeStepOutcome Finish(const std::vector<CubeInPlay>& cubes, const ConfigurationSpace& cspace,
                         const ShortestPathField& receptacle_field, const std::set<int>& delivered);
  // A step abandoned between Start and Finish: nothing is scored, and nothing more is kept.
  void Abandon() { measuring_ = false; }

 private:
  bool UsesStartSpace() const;
  // Both Finishes: `is_delivered(const CubeInPlay&)` says which of the cubes staying in play are delivered.
  template <typename IsDelivered>
  CubeStepOutcome FinishWith(const std::vector<CubeInPlay>& cubes, const ConfigurationSpace& cspace,
                             const ShortestPathField& receptacle_field, IsDelivered is_delivered);

  const EnvConfig& config_;
  Vec2 receptacle_m_;
  std::vector<std::optional<double>> start_distances_m_;  // by cube index; nullopt = not in play at the start
  std::optional<ConfigurationSpace> start_cspace_;        // kept from step to step for its storage
  bool measuring_ = false;                                // between Start and Finish
  bool start_cspace_kept_ = false;                        // start_cspace_ holds this step's start
};

}  // namespace sam::sim
