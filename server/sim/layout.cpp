#include "server/sim/layout.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "server/sim/constants.h"

namespace sam::sim {
namespace {

constexpr int kTriesPerLayout = 10;
constexpr int kTriesPerColumn = 100;
constexpr int kMaxStartTries = 10000;

Vec2 Rotate(Vec2 v, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * v.x_m - s * v.y_m, s * v.x_m + c * v.y_m};
}

double PointSegmentDistance(Vec2 p, Vec2 a, Vec2 b) {
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double length_sq = dx * dx + dy * dy;
  double t = length_sq > 0 ? ((p.x_m - a.x_m) * dx + (p.y_m - a.y_m) * dy) / length_sq : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return Distance(p, {a.x_m + t * dx, a.y_m + t * dy});
}

// Distance from a point to a convex counter-clockwise polygon (0 inside).
double PointPolygonDistance(Vec2 p, const std::vector<Vec2>& polygon) {
  bool inside = true;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2 a = polygon[k], b = polygon[(k + 1) % polygon.size()];
    const double cross = (b.x_m - a.x_m) * (p.y_m - a.y_m) - (b.y_m - a.y_m) * (p.x_m - a.x_m);
    if (cross < 0) inside = false;
    nearest = std::min(nearest, PointSegmentDistance(p, a, b));
  }
  return inside ? 0.0 : nearest;
}

double DistanceToObstacles(Vec2 p, const std::vector<Obstacle>& obstacles) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& obstacle : obstacles) {
    for (const auto& polygon : ObstacleFootprints(obstacle))
      nearest = std::min(nearest, PointPolygonDistance(p, polygon));
  }
  return nearest;
}

Obstacle Box(ObstacleKind kind, double x_m, double y_m, double length_m, double width_m) {
  return Obstacle{kind, Pose2{x_m, y_m, 0.0}, length_m, width_m};
}

Vec2 HalfSize(const Obstacle& box) { return {box.length_m / 2, box.width_m / 2}; }

Obstacle CornerFillet(Vec2 corner, double heading_rad) {
  const double offset_m = kRoundedCornerWidth_m / std::sqrt(2.0);
  const double direction = heading_rad - std::numbers::pi / 4;
  return Obstacle{ObstacleKind::kCornerFillet,
                  Pose2{corner.x_m + offset_m * std::cos(direction), corner.y_m + offset_m * std::sin(direction),
                        heading_rad},
                  kRoundedCornerWidth_m, kRoundedCornerWidth_m};
}

std::vector<Obstacle> RandomColumns(const EnvConfig& config, const std::vector<Obstacle>& walls, int max_columns,
                                    Random& random) {
  const double length = config.room_length, width = config.room_width;
  const int num_columns = random.UniformInt(max_columns) + 1;
  const Vec2 receptacle = ReceptacleCenter(length, width);
  const Vec2 receptacle_half{kReceptacleWidth_m / 2, kReceptacleWidth_m / 2};
  const Vec2 column_half{kColumnSide_m / 2, kColumnSide_m / 2};
  const double margin_m = 2 * kColumnBuffer_m + kColumnSide_m / 2;

  std::vector<Obstacle> columns;
  for (int layout_try = 0; layout_try < kTriesPerLayout; ++layout_try) {
    columns.clear();
    for (int c = 0; c < num_columns; ++c) {
      for (int column_try = 0; column_try < kTriesPerColumn; ++column_try) {
        const double x = random.Uniform(-length / 2 + margin_m, length / 2 - margin_m);
        const double y = random.Uniform(-width / 2 + margin_m, width / 2 - margin_m);
        const Vec2 center{x, y};
        // The column grown by the buffer must not touch the receptacle, the grown walls or the grown columns.
        bool clear = AxisAlignedBoxDistance(center, column_half, receptacle, receptacle_half) > kColumnBuffer_m;
        for (const auto& wall : walls) {
          clear = clear && AxisAlignedBoxDistance(center, column_half, wall.pose.position(), HalfSize(wall)) >
                               2 * kColumnBuffer_m;
        }
        for (const auto& other : columns) {
          clear = clear &&
                  AxisAlignedBoxDistance(center, column_half, other.pose.position(), column_half) > 2 * kColumnBuffer_m;
        }
        if (clear) {
          columns.push_back(Box(ObstacleKind::kColumn, x, y, kColumnSide_m, kColumnSide_m));
          break;
        }
      }
    }
    if (static_cast<int>(columns.size()) == num_columns) break;
  }
  return columns;
}

std::vector<Obstacle> RandomDivider(const EnvConfig& config, Random& random) {
  const double length = config.room_length, width = config.room_width;
  const double margin_m = (2 + std::sqrt(2.0)) * kRoundedCornerWidth_m + kDividerThickness_m / 2;
  const Vec2 receptacle = ReceptacleCenter(length, width);
  const Vec2 receptacle_half{kReceptacleWidth_m / 2, kReceptacleWidth_m / 2};
  const Vec2 divider_half{kDividerLength_m / 2, kDividerThickness_m / 2};
  for (int attempt = 0; attempt < kTriesPerLayout * kTriesPerColumn; ++attempt) {
    const double x = length / 2 - kDividerLength_m / 2;
    const double y = random.Uniform(-width / 2 + margin_m, width / 2 - margin_m);
    if (AxisAlignedBoxDistance({x, y}, divider_half, receptacle, receptacle_half) > 0) {
      return {Box(ObstacleKind::kDivider, x, y, kDividerLength_m, kDividerThickness_m)};
    }
  }
  return {};
}

}  // namespace

const std::vector<std::array<Vec2, 3>>& CornerFilletTriangles() {
  // A square of side w whose corner (-w/2, w/2) is the room corner, less a quarter disk centred at
  // (w/2, -w/2), approximated by the facets through p1 and p2 (the authors' corner mesh).
  static const std::vector<std::array<Vec2, 3>> triangles = [] {
    const double h = kRoundedCornerWidth_m / 2;
    const Vec2 corner{-h, h}, top_right{h, h}, bottom_left{-h, -h};
    const Vec2 p1{0.004148, 0.031208}, p2{-0.031208, -0.004148};
    // Counter-clockwise order.
    return std::vector<std::array<Vec2, 3>>{{corner, p1, top_right}, {corner, p2, p1}, {corner, bottom_left, p2}};
  }();
  return triangles;
}

std::vector<std::vector<Vec2>> ObstacleFootprints(const Obstacle& obstacle) {
  std::vector<std::vector<Vec2>> polygons;
  const Vec2 center = obstacle.pose.position();
  auto place = [&](Vec2 local) {
    const Vec2 r = Rotate(local, obstacle.pose.heading_rad);
    return Vec2{center.x_m + r.x_m, center.y_m + r.y_m};
  };
  if (obstacle.kind == ObstacleKind::kCornerFillet) {
    for (const auto& triangle : CornerFilletTriangles()) {
      polygons.push_back({place(triangle[0]), place(triangle[1]), place(triangle[2])});
    }
  } else {
    const double hl = obstacle.length_m / 2, hw = obstacle.width_m / 2;
    polygons.push_back({place({-hl, -hw}), place({hl, -hw}), place({hl, hw}), place({-hl, hw})});
  }
  return polygons;
}

Vec2 ReceptacleCenter(double room_length_m, double room_width_m) {
  return {room_length_m / 2 - kReceptacleWidth_m / 2, room_width_m / 2 - kReceptacleWidth_m / 2};
}

bool CubeInReceptacle(Vec2 position, double room_length_m, double room_width_m) {
  Vec2 p = position;
  if (std::abs(p.x_m) + kCubeWidth_m / 2 > room_length_m / 2) {
    p.x_m = std::copysign(room_length_m / 2 - kCubeWidth_m, p.x_m);
  }
  if (std::abs(p.y_m) + kCubeWidth_m / 2 > room_width_m / 2) {
    p.y_m = std::copysign(room_width_m / 2 - kCubeWidth_m, p.y_m);
  }
  const Vec2 receptacle = ReceptacleCenter(room_length_m, room_width_m);
  const double half_m = (kReceptacleWidth_m - kCubeWidth_m) / 2;
  return std::abs(p.x_m - receptacle.x_m) < half_m && std::abs(p.y_m - receptacle.y_m) < half_m;
}

double AxisAlignedBoxDistance(Vec2 center_a, Vec2 half_a, Vec2 center_b, Vec2 half_b) {
  const double dx = std::max(0.0, std::abs(center_a.x_m - center_b.x_m) - (half_a.x_m + half_b.x_m));
  const double dy = std::max(0.0, std::abs(center_a.y_m - center_b.y_m) - (half_a.y_m + half_b.y_m));
  return std::hypot(dx, dy);
}

std::vector<Obstacle> GenerateObstacles(const EnvConfig& config, Random& random) {
  const double length = config.room_length, width = config.room_width, t = kWallThickness_m;
  std::vector<Obstacle> obstacles = {
      Box(ObstacleKind::kWall, -length / 2 - t / 2, 0, t, width),
      Box(ObstacleKind::kWall, length / 2 + t / 2, 0, t, width),
      Box(ObstacleKind::kWall, 0, -width / 2 - t / 2, length + 2 * t, t),
      Box(ObstacleKind::kWall, 0, width / 2 + t / 2, length + 2 * t, t),
  };
  const std::vector<Obstacle> walls = obstacles;

  std::vector<Obstacle> interior;
  switch (config.obstacle_config) {
    case ObstacleConfig::kSmallEmpty: break;
    case ObstacleConfig::kSmallColumns: interior = RandomColumns(config, walls, 3, random); break;
    case ObstacleConfig::kLargeColumns: interior = RandomColumns(config, walls, 8, random); break;
    case ObstacleConfig::kLargeDivider: interior = RandomDivider(config, random); break;
  }
  obstacles.insert(obstacles.end(), interior.begin(), interior.end());

  // Fillets in the three corners without the receptacle (top-left, bottom-right, bottom-left).
  const Vec2 corners[4] = {{-length / 2, width / 2},
                           {length / 2, width / 2},
                           {length / 2, -width / 2},
                           {-length / 2, -width / 2}};
  for (int k = 0; k < 4; ++k) {
    if (k == 1) continue;
    obstacles.push_back(CornerFillet(corners[k], -k * std::numbers::pi / 2));
  }
  // Fillets where the divider meets the right wall.
  for (const auto& obstacle : interior) {
    if (obstacle.kind != ObstacleKind::kDivider) continue;
    const double y = obstacle.pose.y_m;
    obstacles.push_back(CornerFillet({length / 2, y - obstacle.width_m / 2}, -std::numbers::pi / 2));
    obstacles.push_back(CornerFillet({length / 2, y + obstacle.width_m / 2}, std::numbers::pi));
  }
  return obstacles;
}

RoomLayout GenerateRoomLayout(const EnvConfig& config, Random& random) {
  RoomLayout layout;
  layout.room_length_m = config.room_length;
  layout.room_width_m = config.room_width;
  layout.receptacle_center_m = ReceptacleCenter(config.room_length, config.room_width);
  layout.obstacles = GenerateObstacles(config, random);

  auto random_position = [&](double clearance_m) {
    return Vec2{random.Uniform(-config.room_length / 2 + clearance_m, config.room_length / 2 - clearance_m),
                random.Uniform(-config.room_width / 2 + clearance_m, config.room_width / 2 - clearance_m)};
  };

  // The authors draw the robot clear of the walls only and each cube anywhere outside the
  // receptacle, so either may start inside a column or the divider and be pushed out, or stay
  // wedged, while the world settles. spawn_clear_of_obstacles draws again until it is clear.
  const bool clear = config.spawn_clear_of_obstacles;
  Vec2 robot = random_position(kRobotRadius_m);
  for (int attempt = 0;
       clear && attempt < kMaxStartTries && DistanceToObstacles(robot, layout.obstacles) <= kRobotRadius_m; ++attempt) {
    robot = random_position(kRobotRadius_m);
  }
  layout.robot_start = Pose2{robot.x_m, robot.y_m, random.Uniform(-std::numbers::pi, std::numbers::pi)};

  const double cube_clearance_m = kCubeWidth_m / std::sqrt(2.0);  // a cube's half diagonal
  for (int c = 0; c < config.num_cubes; ++c) {
    const double yaw = random.Uniform(-std::numbers::pi, std::numbers::pi);
    Vec2 cube = random_position(kCubeWidth_m / 2);
    for (int attempt = 0; attempt < kMaxStartTries; ++attempt) {
      if (!CubeInReceptacle(cube, config.room_length, config.room_width) &&
          (!clear || DistanceToObstacles(cube, layout.obstacles) > cube_clearance_m)) {
        break;
      }
      cube = random_position(kCubeWidth_m / 2);
    }
    layout.cube_starts.push_back(Pose2{cube.x_m, cube.y_m, yaw});
  }
  return layout;
}

}  // namespace sam::sim
