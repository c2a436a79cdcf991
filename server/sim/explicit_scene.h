// A room given instead of drawn: the static obstacles (boxes and corner fillets), the robot's
// pose and the cubes' poses, for replaying a recorded or measured scene (the fidelity harness
// loads the authors' layouts with it; the robot bridge can describe a measured tabletop).
// JSON form (metres and radians; walls are boxes too):
//   {"room_length_m": 1.0, "room_width_m": 0.5,
//    "obstacles": [{"kind": "box", "x_m": 0, "y_m": 0.95, "heading_rad": 0, "length_m": 3.8, "width_m": 1.4},
//                  {"kind": "corner", "x_m": -0.4497, "y_m": 0.1997, "heading_rad": 0}],
//    "robot": {"x_m": 0.3, "y_m": 0.1, "heading_rad": 0.78},
//    "cubes": [{"x_m": -0.19, "y_m": -0.2, "heading_rad": -0.73}]}
// Cubes rest upright on the floor.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "server/sim/config.h"
#include "server/sim/layout.h"

namespace sam::sim {

struct ExplicitScene {
  double room_length_m = 0.0;
  double room_width_m = 0.0;
  std::vector<Obstacle> obstacles;  // kinds: kColumn for any box ("box"), kCornerFillet ("corner")
  Pose2 robot;
  std::vector<Pose2> cubes;
};

// Throws ConfigError naming the field, the offending value and what is allowed.
ExplicitScene ParseExplicitScene(std::string_view json_text);
ExplicitScene LoadExplicitScene(const std::string& path);  // also names the file
std::string ExplicitSceneToJson(const ExplicitScene& scene);

// The layout a Reset would otherwise draw. Throws ConfigError when the scene's room is not the
// config's (the receptacle and the maps come from the config) or a pose lies outside the room.
RoomLayout LayoutFromScene(const ExplicitScene& scene, const EnvConfig& config);

}  // namespace sam::sim
