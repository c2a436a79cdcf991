#include "server/sim/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "tests/server/sim/scenes.h"

namespace sam::sim {
namespace {

struct Hit {
  double depth_m = std::numeric_limits<double>::infinity();
  ObjectClass object_class = ObjectClass::kNone;
};

struct Ray {
  double origin[3];
  double direction[3];  // unit
};

// The ray through the centre of pixel (row, col) of the robot's camera (60° vertical field of view,
// 16:9 projection) at `robot`.
Ray PixelRay(const Pose2& robot, int row, int col, double* forward_out) {
  Vec3f position, forward, up;
  CameraFrame(robot, position, forward, up);
  const double right[3] = {forward.y * up.z - forward.z * up.y, forward.z * up.x - forward.x * up.z,
                           forward.x * up.y - forward.y * up.x};
  const double tan_half = std::tan(DegreesToRadians(30.0));
  const double ndc_x = (2.0 * col + 1.0) / kCameraWidth_px - 1.0;
  const double ndc_y = 1.0 - (2.0 * row + 1.0) / kCameraHeight_px;
  Ray ray{{position.x, position.y, position.z}, {}};
  double length = 0;
  const double f[3] = {forward.x, forward.y, forward.z}, u[3] = {up.x, up.y, up.z};
  for (int k = 0; k < 3; ++k) {
    ray.direction[k] = f[k] + ndc_y * tan_half * u[k] + ndc_x * tan_half * (16.0 / 9.0) * right[k];
    length += ray.direction[k] * ray.direction[k];
    forward_out[k] = f[k];
  }
  for (double& d : ray.direction) d /= std::sqrt(length);
  return ray;
}

// Slab intersection of a ray with an axis-aligned box; distance along the ray.
std::optional<double> IntersectBox(const Ray& ray, const double lo[3], const double hi[3]) {
  double t_near = 0, t_far = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(ray.direction[k]) < 1e-12) {
      if (ray.origin[k] < lo[k] || ray.origin[k] > hi[k]) return std::nullopt;
      continue;
    }
    double t0 = (lo[k] - ray.origin[k]) / ray.direction[k], t1 = (hi[k] - ray.origin[k]) / ray.direction[k];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  if (t_near > t_far) return std::nullopt;
  return t_near;
}

// Casts against the floor (receptacle on it), the walls and the given axis-aligned boxes.
Hit CastRay(const Ray& ray, const double forward[3], const RoomLayout& layout, const std::vector<Obstacle>& boxes,
            ObjectClass box_class) {
  double best_t = std::numeric_limits<double>::infinity();
  ObjectClass best_class = ObjectClass::kNone;
  if (ray.direction[2] < 0) {
    const double t = -ray.origin[2] / ray.direction[2];
    const double x = ray.origin[0] + t * ray.direction[0], y = ray.origin[1] + t * ray.direction[1];
    best_t = t;
    const Vec2 r = layout.receptacle_center_m;
    best_class =
        (std::abs(x - r.x_m) < 0.075 && std::abs(y - r.y_m) < 0.075) ? ObjectClass::kReceptacle : ObjectClass::kFloor;
  }
  auto consider = [&](const Obstacle& box, double z_lo, double z_hi, ObjectClass object_class) {
    const double lo[3] = {box.pose.x_m - box.length_m / 2, box.pose.y_m - box.width_m / 2, z_lo};
    const double hi[3] = {box.pose.x_m + box.length_m / 2, box.pose.y_m + box.width_m / 2, z_hi};
    if (auto t = IntersectBox(ray, lo, hi); t && *t < best_t) {
      best_t = *t;
      best_class = object_class;
    }
  };
  for (const Obstacle& obstacle : layout.obstacles) {
    if (obstacle.kind == ObstacleKind::kWall || obstacle.kind == ObstacleKind::kColumn) {
      consider(obstacle, 0.0, kWallHeight_m, ObjectClass::kObstacle);
    }
  }
  for (const Obstacle& box : boxes) consider(box, 0.0, kCubeWidth_m, box_class);
  Hit hit;
  hit.object_class = best_class;
  hit.depth_m =
      best_t * (ray.direction[0] * forward[0] + ray.direction[1] * forward[1] + ray.direction[2] * forward[2]);
  return hit;
}

TEST(Camera, DepthAndClassMatchRayBoxIntersection) {
  // A room with one column ahead of the robot and one axis-aligned cube; no fillets in view.
  RoomLayout layout = testing::EmptyRoom(Pose2{-0.25, 0.0, 0.0}, {}, {testing::Column(0.05, -0.05)});
  std::erase_if(layout.obstacles, [](const Obstacle& o) { return o.kind == ObstacleKind::kCornerFillet; });
  const Obstacle cube{ObstacleKind::kColumn, Pose2{-0.1, 0.08, 0.0}, kCubeWidth_m, kCubeWidth_m};

  Camera camera;
  camera.SetStaticScene(layout);
  const Pose2 robot{-0.25, 0.0, 0.0};
  const CameraImage& image = camera.Render(robot, {CubeRenderPose{Pose2{-0.1, 0.08, 0.0}, kCubeWidth_m / 2}});

  int compared = 0, classes_seen[6] = {};
  for (int row = 3; row < kCameraHeight_px; row += 9) {
    for (int col = 2; col < kCameraWidth_px; col += 11) {
      double forward[3];
      const Ray ray = PixelRay(robot, row, col, forward);
      const Hit expected = CastRay(ray, forward, layout, {cube}, ObjectClass::kCube);
      // Skip pixels within a pixel's width of an edge, where either answer is right.
      bool near_edge = false;
      for (int dr = -1; dr <= 1 && !near_edge; ++dr) {
        for (int dc = -1; dc <= 1 && !near_edge; ++dc) {
          double f2[3];
          const Hit neighbour =
              CastRay(PixelRay(robot, row + dr, col + dc, f2), f2, layout, {cube}, ObjectClass::kCube);
          near_edge = neighbour.object_class != expected.object_class;
        }
      }
      if (near_edge) continue;
      SCOPED_TRACE("pixel " + std::to_string(row) + "," + std::to_string(col));
      EXPECT_EQ(image.ClassAt(row, col), expected.object_class);
      EXPECT_NEAR(image.DepthAt(row, col), expected.depth_m, 2e-3 * expected.depth_m + 1e-4);
      ++compared;
      ++classes_seen[static_cast<int>(expected.object_class)];
    }
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(classes_seen[static_cast<int>(ObjectClass::kFloor)], 10);
  EXPECT_GT(classes_seen[static_cast<int>(ObjectClass::kObstacle)], 10);
  EXPECT_GT(classes_seen[static_cast<int>(ObjectClass::kCube)], 2);
}

TEST(Camera, SeesTheReceptacleOnTheFloor) {
  const RoomLayout layout = testing::EmptyRoom(Pose2{0.2, 0.05, 0.6}, {});
  Camera camera;
  camera.SetStaticScene(layout);
  const Pose2 robot{0.2, 0.05, 0.6};
  const CameraImage& image = camera.Render(robot, {});
  int receptacle_pixels = 0;
  for (int row = 0; row < kCameraHeight_px; ++row) {
    for (int col = 0; col < kCameraWidth_px; ++col) {
      if (image.ClassAt(row, col) != ObjectClass::kReceptacle) continue;
      ++receptacle_pixels;
      const Vec3f& p = image.PointAt(row, col);
      EXPECT_NEAR(p.x, 0.425, 0.075 + 1e-3);
      EXPECT_NEAR(p.y, 0.175, 0.075 + 1e-3);
      EXPECT_NEAR(p.z, 0.0, 1e-3);
    }
  }
  EXPECT_GT(receptacle_pixels, 100);
}

TEST(Camera, ManyCamerasInOneProcess) {
  const RoomLayout layout = testing::EmptyRoom(Pose2{0, 0, 0}, {});
  Camera first, second;
  first.SetStaticScene(layout);
  second.SetStaticScene(layout);
  const CameraImage a = first.Render(Pose2{0, 0, 0}, {});
  const CameraImage& b = second.Render(Pose2{0, 0, 0}, {});
  EXPECT_EQ(a.classes, b.classes);
  EXPECT_FALSE(EglContext::PlatformName().empty());
}

}  // namespace
}  // namespace sam::sim
