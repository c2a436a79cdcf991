// A scripted player for the bridge's tests: from the mirror's scene (in process or by GetScene),
// the action pixel whose blade target is nearest a room point, and a two-move pushing routine
// (go behind the cube nearest the receptacle, then drive through it towards the receptacle).
#pragma once

#include "server/sim/config.h"
#include "server/sim/environment.h"
#include "server/sim/geometry.h"

namespace sam::testing {

// The action whose blade target (sim::DecodeBladeTarget from the scene's robot) is nearest `target`.
int ActionTowards(const sim::EnvConfig& config, const sim::Pose2& robot, sim::Vec2 target);

// The next action of the pushing routine for `scene`; -1 when no cube is left.
int NextPushAction(const sim::EnvConfig& config, const sim::SceneSnapshot& scene);

}  // namespace sam::testing
