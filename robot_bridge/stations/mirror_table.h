// The mirror's episode from what the camera sees: the room's static obstacles (its preset's walls
// and corner fillets: what a tabletop room has; columns and dividers are not mirrored), the
// tracked robot and one mirror cube per tracked cube, poses kept inside the room.
#pragma once

#include <map>
#include <vector>

#include "server/sim/config.h"
#include "server/sim/explicit_scene.h"
#include "server/sim/geometry.h"
#include "server/sim/layout.h"

namespace sam::bridge {

struct MirrorTable {
  sim::ExplicitScene scene;
  std::map<int, int> cube_index_by_tag;  // tag id -> the mirror's cube index
};

// The walls and corner fillets of `config`'s room, as a Reset would build them.
std::vector<sim::Obstacle> RoomWallsAndFillets(const sim::EnvConfig& config);

// `pose` moved the least into the room (|x| <= length/2 - margin, |y| <= width/2 - margin):
// tracking noise may put a body touching a wall a millimetre outside.
sim::Pose2 ClampedIntoRoom(const sim::Pose2& pose, double room_length_m, double room_width_m, double margin_m = 0.0);

// Cubes in tag-id order, so the same table gives the same cube indices. `obstacles` are the
// room's static obstacles: RoomWallsAndFillets, or a measured scene's (StationConfig::measured_obstacles).
MirrorTable MirrorTableFromTracking(const sim::EnvConfig& config, const std::vector<sim::Obstacle>& obstacles,
                                    const sim::Pose2& robot, const std::map<int, sim::Pose2>& cubes_by_tag);

}  // namespace sam::bridge
