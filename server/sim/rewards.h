// Rewards: cubes knocked out of play, the partial reward distance of a cube to the
// receptacle (shortest path over the step's starting configuration space, or Euclidean).
#pragma once

#include <optional>

#include "server/sim/config.h"
#include "server/sim/configuration_space.h"
#include "server/sim/geometry.h"
#include "server/sim/shortest_path_field.h"

namespace sam::sim {

// A cube above the wall top or sunk below a quarter of its size leaves play without reward.
bool CubeOutOfPlay(double cube_z_m);

// Distance from a cube to the receptacle for partial rewards. With shortest-path partial
// rewards, `cspace` and `receptacle_field` are those of the step's start; nullopt if the cube's
// (snapped) pixel cannot reach the receptacle.
std::optional<double> CubeDistanceToReceptacle_m(const EnvConfig& config, Vec2 cube, Vec2 receptacle,
                                                  const ConfigurationSpace* cspace,
                                                  const ShortestPathField* receptacle_field);

}  // namespace sam::sim
