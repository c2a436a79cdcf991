// A SmallEmpty table as a person sets it for a test: the preset room's walls and corner fillets,
// any `extra` obstacles (a box the mirror does not know), the robot and the cubes where given.
#pragma once

#include <vector>

#include "server/sim/explicit_scene.h"

namespace sam::testing {

sim::ExplicitScene SmallEmptyTable(const sim::Pose2& robot, std::vector<sim::Pose2> cubes,
                                   const std::vector<sim::Obstacle>& extra = {});

}  // namespace sam::testing
