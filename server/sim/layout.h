// Seeded room generation: walls, corner fillets, columns, divider, cube and robot starts.
#pragma once

#include <array>
#include <vector>

#include "server/sim/config.h"
#include "server/sim/geometry.h"
#include "server/sim/random.h"

namespace sam::sim {

enum class ObstacleKind { kWall, kColumn, kDivider, kCornerFillet };

// A static obstacle: a box (length along its heading, width across), or a corner fillet prism
// whose outline is CornerFilletTriangles() placed at `pose`.
struct Obstacle {
  ObstacleKind kind = ObstacleKind::kWall;
  Pose2 pose;
  double length_m = 0.0;
  double width_m = 0.0;
};

struct RoomLayout {
  double room_length_m = 0.0;
  double room_width_m = 0.0;
  Vec2 receptacle_center_m;
  std::vector<Obstacle> obstacles;
  Pose2 robot_start;
  std::vector<Pose2> cube_starts;
};

// The fillet's three convex pieces (a quarter circle of three facets cut out of a square), in
// its own frame; the square's corner at (-w/2, w/2) sits in the room corner.
const std::vector<std::array<Vec2, 3>>& CornerFilletTriangles();

// The outline of an obstacle seen from above, counter-clockwise (one polygon per convex piece).
std::vector<std::vector<Vec2>> ObstacleFootprints(const Obstacle& obstacle);

Vec2 ReceptacleCenter(double room_length_m, double room_width_m);

// Whether a cube centred at `position` counts as delivered, after pulling a cube
// squeezed against a wall back inside.
bool CubeInReceptacle(Vec2 position, double room_length_m, double room_width_m);

// Draws the static obstacles, the robot start and the cube starts from `random`.
RoomLayout GenerateRoomLayout(const EnvConfig& config, Random& random);

// The obstacles alone (walls, fillets, columns or divider), drawn from `random`.
std::vector<Obstacle> GenerateObstacles(const EnvConfig& config, Random& random);

// Distance between two axis-aligned rectangles given by centre and half sizes (0 if they touch).
double AxisAlignedBoxDistance(Vec2 center_a, Vec2 half_a, Vec2 center_b, Vec2 half_b);

}  // namespace sam::sim
