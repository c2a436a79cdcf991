// The robot's forward-facing RGB-D camera, rendered headless through EGL: for every
// pixel the world point it sees and that point's object class. Boxes of one kind are drawn in
// one instanced draw.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "server/sim/constants.h"
#include "server/sim/egl_context.h"
#include "server/sim/geometry.h"
#include "server/sim/layout.h"

namespace sam::sim {

struct Vec3f {
  float x = 0, y = 0, z = 0;
};

struct CameraImage {
  int width = kCameraWidth_px;
  int height = kCameraHeight_px;
  std::vector<Vec3f> points;         // world point per pixel, row 0 at the top of the image
  std::vector<ObjectClass> classes;  // kNone where nothing was hit
  Vec3f camera_position;
  Vec3f forward;  // unit optical axis

  ObjectClass ClassAt(int row, int col) const { return classes[static_cast<std::size_t>(row) * width + col]; }
  const Vec3f& PointAt(int row, int col) const { return points[static_cast<std::size_t>(row) * width + col]; }
  // Depth along the optical axis, in metres (what a depth camera reports).
  double DepthAt(int row, int col) const;
};

// The pose of a dynamic box (cube) for rendering.
struct CubeRenderPose {
  Pose2 pose;
  double z_m = 0.0;
};

// Camera pose for a robot pose: at the robot origin, kCameraHeight_m up, pitched 30° down.
void CameraFrame(const Pose2& robot, Vec3f& position, Vec3f& forward, Vec3f& up);

class Camera {
 public:
  Camera();  // creates this camera's EGL context; throws RenderError
  ~Camera();
  Camera(const Camera&) = delete;
  Camera& operator=(const Camera&) = delete;

  // Uploads the static scene of a new layout: floor, receptacle, walls, fillets, columns, divider.
  void SetStaticScene(const RoomLayout& layout);

  // Renders from `robot`'s camera, with the robot body and the given cubes in the scene.
  const CameraImage& Render(const Pose2& robot, const std::vector<CubeRenderPose>& cubes);

 private:
  struct GlState;
  EglContext context_;
  std::unique_ptr<GlState> gl_;
  CameraImage image_;
};

}  // namespace sam::sim
