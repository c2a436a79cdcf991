#include "server/sim/camera.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <array>
#include <cmath>
#include <string>

namespace sam::sim {
namespace {

constexpr double kReceptacleLift_m = 0.0001;
constexpr int kCylinderSegments = 16;

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in float a_class;
layout(location = 2) in vec4 i_pose;  // x, y, z, yaw
uniform mat4 u_view_projection;
out vec3 v_world;
flat out float v_class;
void main() {
  float c = cos(i_pose.w), s = sin(i_pose.w);
  vec3 p = vec3(c * a_position.x - s * a_position.y, s * a_position.x + c * a_position.y, a_position.z) + i_pose.xyz;
  v_world = p;
  v_class = a_class;
  gl_Position = u_view_projection * vec4(p, 1.0);
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 v_world;
flat in float v_class;
layout(location = 0) out vec4 o_point_and_class;
void main() { o_point_and_class = vec4(v_world, v_class); }
)";

struct Vertex {
  float x, y, z, object_class;
};

using Mesh = std::vector<Vertex>;

void AddTriangle(Mesh& mesh, Vec3f a, Vec3f b, Vec3f c, ObjectClass object_class) {
  const float k = static_cast<float>(object_class);
  mesh.push_back({a.x, a.y, a.z, k});
  mesh.push_back({b.x, b.y, b.z, k});
  mesh.push_back({c.x, c.y, c.z, k});
}

// A vertical prism over a convex counter-clockwise polygon, outward-facing (front faces CCW).
void AddPrism(Mesh& mesh, const std::vector<Vec2>& polygon, double z_bottom, double z_top, bool with_bottom,
              ObjectClass object_class) {
  auto at = [](Vec2 v, double z) {
    return Vec3f{static_cast<float>(v.x_m), static_cast<float>(v.y_m), static_cast<float>(z)};
  };
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = polygon[k], b = polygon[(k + 1) % n];
    AddTriangle(mesh, at(a, z_bottom), at(b, z_bottom), at(b, z_top), object_class);
    AddTriangle(mesh, at(a, z_bottom), at(b, z_top), at(a, z_top), object_class);
  }
  for (std::size_t k = 1; k + 1 < n; ++k) {
    AddTriangle(mesh, at(polygon[0], z_top), at(polygon[k], z_top), at(polygon[k + 1], z_top), object_class);
    if (with_bottom) {
      AddTriangle(mesh, at(polygon[0], z_bottom), at(polygon[k + 1], z_bottom), at(polygon[k], z_bottom), object_class);
    }
  }
}

std::vector<Vec2> Rectangle(double x_min, double y_min, double x_max, double y_max) {
  return {{x_min, y_min}, {x_max, y_min}, {x_max, y_max}, {x_min, y_max}};
}

void AddFloorQuad(Mesh& mesh, const std::vector<Vec2>& quad, double z, ObjectClass object_class) {
  auto at = [z](Vec2 v) { return Vec3f{static_cast<float>(v.x_m), static_cast<float>(v.y_m), static_cast<float>(z)}; };
  AddTriangle(mesh, at(quad[0]), at(quad[1]), at(quad[2]), object_class);
  AddTriangle(mesh, at(quad[0]), at(quad[2]), at(quad[3]), object_class);
}

Mesh CubeMesh() {
  Mesh mesh;
  const double h = kCubeWidth_m / 2;
  AddPrism(mesh, Rectangle(-h, -h, h, h), -h, h, true, ObjectClass::kCube);
  return mesh;
}

Mesh RobotMesh() {
  Mesh mesh;
  const double box_x0 = kRobotBoxOffset_m - kRobotBoxLength_m / 2, box_x1 = kRobotBoxOffset_m + kRobotBoxLength_m / 2;
  AddPrism(mesh, Rectangle(box_x0, -kRobotBoxWidth_m / 2, box_x1, kRobotBoxWidth_m / 2), 0, kRobotHeight_m, false,
           ObjectClass::kRobot);
  std::vector<Vec2> circle;
  for (int k = 0; k < kCylinderSegments; ++k) {
    const double angle = 2 * std::numbers::pi * k / kCylinderSegments;
    circle.push_back(
        {kRobotCylinderOffset_m + kRobotCylinderRadius_m * std::cos(angle), kRobotCylinderRadius_m * std::sin(angle)});
  }
  AddPrism(mesh, circle, 0, kRobotHeight_m, false, ObjectClass::kRobot);
  return mesh;
}

Mesh StaticSceneMesh(const RoomLayout& layout) {
  Mesh mesh;
  const double hl = layout.room_length_m / 2 + kWallThickness_m, hw = layout.room_width_m / 2 + kWallThickness_m;
  AddFloorQuad(mesh, Rectangle(-hl, -hw, hl, hw), 0.0, ObjectClass::kFloor);
  const Vec2 r = layout.receptacle_center_m;
  const double hr = kReceptacleWidth_m / 2;
  AddFloorQuad(mesh, Rectangle(r.x_m - hr, r.y_m - hr, r.x_m + hr, r.y_m + hr), kReceptacleLift_m,
               ObjectClass::kReceptacle);
  for (const Obstacle& obstacle : layout.obstacles) {
    for (const auto& polygon : ObstacleFootprints(obstacle)) {
      AddPrism(mesh, polygon, 0.0, kWallHeight_m, false, ObjectClass::kObstacle);
    }
  }
  return mesh;
}

std::array<float, 16> ViewProjection(const Vec3f& eye, const Vec3f& forward, const Vec3f& up) {
  // Right-handed look-at (camera looks down -z) times a perspective projection, column-major.
  const Vec3f f = forward;
  const Vec3f s{f.y * up.z - f.z * up.y, f.z * up.x - f.x * up.z, f.x * up.y - f.y * up.x};  // right
  const Vec3f u{s.y * f.z - s.z * f.y, s.z * f.x - s.x * f.z, s.x * f.y - s.y * f.x};
  const double tan_half = std::tan(DegreesToRadians(kCameraVerticalFov_deg) / 2);
  const double aspect = 16.0 / 9.0;
  const double n = kCameraNear_m, fa = kCameraFar_m;
  const double p00 = 1.0 / (aspect * tan_half), p11 = 1.0 / tan_half;
  const double p22 = -(fa + n) / (fa - n), p23 = -2.0 * fa * n / (fa - n);
  // View rows: s, u, -f; translation -dot(row, eye).
  const double view[3][4] = {
      {s.x, s.y, s.z, -(s.x * eye.x + s.y * eye.y + s.z * eye.z)},
      {u.x, u.y, u.z, -(u.x * eye.x + u.y * eye.y + u.z * eye.z)},
      {-f.x, -f.y, -f.z, (f.x * eye.x + f.y * eye.y + f.z * eye.z)},
  };
  std::array<float, 16> m{};
  for (int col = 0; col < 4; ++col) {
    m[col * 4 + 0] = static_cast<float>(p00 * view[0][col]);
    m[col * 4 + 1] = static_cast<float>(p11 * view[1][col]);
    m[col * 4 + 2] = static_cast<float>(p22 * view[2][col] + (col == 3 ? p23 : 0.0));
    m[col * 4 + 3] = static_cast<float>(-view[2][col]);
  }
  return m;
}

GLuint CompileShader(GLenum type, const char* source) {
  GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    throw RenderError(std::string("camera shader failed to compile: ") + log);
  }
  return shader;
}

}  // namespace

double CameraImage::DepthAt(int row, int col) const {
  const Vec3f& p = PointAt(row, col);
  return (p.x - camera_position.x) * forward.x + (p.y - camera_position.y) * forward.y +
         (p.z - camera_position.z) * forward.z;
}

void CameraFrame(const Pose2& robot, Vec3f& position, Vec3f& forward, Vec3f& up) {
  const double pitch = DegreesToRadians(kCameraPitch_deg);  // negative: looking down
  const double c = std::cos(robot.heading_rad), s = std::sin(robot.heading_rad);
  position = Vec3f{static_cast<float>(robot.x_m), static_cast<float>(robot.y_m), static_cast<float>(kCameraHeight_m)};
  forward = Vec3f{static_cast<float>(std::cos(pitch) * c), static_cast<float>(std::cos(pitch) * s),
                  static_cast<float>(std::sin(pitch))};
  up = Vec3f{static_cast<float>(-std::sin(pitch) * c), static_cast<float>(-std::sin(pitch) * s),
             static_cast<float>(std::cos(pitch))};
}

struct Camera::GlState {
  GLuint program = 0, framebuffer = 0, color = 0, depth = 0;
  GLint view_projection_location = -1;
  struct Batch {
    GLuint vao = 0, mesh_vbo = 0, instance_vbo = 0;
    GLsizei vertex_count = 0;
  };
  Batch static_scene, cubes, robot;
  std::vector<float> readback;
  std::vector<float> instance_poses;

  void CreateBatch(Batch& batch, const Mesh& mesh) {
    glGenVertexArrays(1, &batch.vao);
    glGenBuffers(1, &batch.mesh_vbo);
    glGenBuffers(1, &batch.instance_vbo);
    glBindVertexArray(batch.vao);
    glBindBuffer(GL_ARRAY_BUFFER, batch.mesh_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.size() * sizeof(Vertex)), mesh.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(0));
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(1);
    glBindBuffer(GL_ARRAY_BUFFER, batch.instance_vbo);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), reinterpret_cast<void*>(0));
    glEnableVertexAttribArray(2);
    glVertexAttribDivisor(2, 1);
    glBindVertexArray(0);
    batch.vertex_count = static_cast<GLsizei>(mesh.size());
  }

  void ReplaceMesh(Batch& batch, const Mesh& mesh) {
    glBindBuffer(GL_ARRAY_BUFFER, batch.mesh_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.size() * sizeof(Vertex)), mesh.data(), GL_STATIC_DRAW);
    batch.vertex_count = static_cast<GLsizei>(mesh.size());
  }

  void Draw(const Batch& batch, const std::vector<float>& poses) {
    const auto instances = static_cast<GLsizei>(poses.size() / 4);
    if (instances == 0 || batch.vertex_count == 0) return;
    glBindBuffer(GL_ARRAY_BUFFER, batch.instance_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(poses.size() * sizeof(float)), poses.data(), GL_STREAM_DRAW);
    glBindVertexArray(batch.vao);
    glDrawArraysInstanced(GL_TRIANGLES, 0, batch.vertex_count, instances);
  }
};

Camera::Camera() : gl_(std::make_unique<GlState>()) {
  EglContext::Current current(context_);
  GlState& g = *gl_;
  GLuint vertex = CompileShader(GL_VERTEX_SHADER, kVertexShader);
  GLuint fragment = CompileShader(GL_FRAGMENT_SHADER, kFragmentShader);
  g.program = glCreateProgram();
  glAttachShader(g.program, vertex);
  glAttachShader(g.program, fragment);
  glLinkProgram(g.program);
  GLint linked = 0;
  glGetProgramiv(g.program, GL_LINK_STATUS, &linked);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  if (!linked) throw RenderError("camera shader program failed to link");
  g.view_projection_location = glGetUniformLocation(g.program, "u_view_projection");

  glGenTextures(1, &g.color);
  glBindTexture(GL_TEXTURE_2D, g.color);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, kCameraWidth_px, kCameraHeight_px, 0, GL_RGBA, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glGenRenderbuffers(1, &g.depth);
  glBindRenderbuffer(GL_RENDERBUFFER, g.depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, kCameraWidth_px, kCameraHeight_px);
  glGenFramebuffers(1, &g.framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, g.framebuffer);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, g.color, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, g.depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw RenderError("camera framebuffer (RGBA32F + DEPTH32F) is incomplete");
  }
  g.CreateBatch(g.static_scene, Mesh{});
  g.CreateBatch(g.cubes, CubeMesh());
  g.CreateBatch(g.robot, RobotMesh());
  g.readback.resize(static_cast<std::size_t>(kCameraWidth_px) * kCameraHeight_px * 4);
  image_.points.resize(static_cast<std::size_t>(kCameraWidth_px) * kCameraHeight_px);
  image_.classes.resize(image_.points.size());
}

Camera::~Camera() {
  try {
    EglContext::Current current(context_);
    GlState& g = *gl_;
    for (auto* batch : {&g.static_scene, &g.cubes, &g.robot}) {
      glDeleteVertexArrays(1, &batch->vao);
      glDeleteBuffers(1, &batch->mesh_vbo);
      glDeleteBuffers(1, &batch->instance_vbo);
    }
    glDeleteFramebuffers(1, &g.framebuffer);
    glDeleteRenderbuffers(1, &g.depth);
    glDeleteTextures(1, &g.color);
    glDeleteProgram(g.program);
  } catch (const RenderError&) {
    // The context is destroyed with its objects anyway.
  }
}

void Camera::SetStaticScene(const RoomLayout& layout) {
  EglContext::Current current(context_);
  gl_->ReplaceMesh(gl_->static_scene, StaticSceneMesh(layout));
}

const CameraImage& Camera::Render(const Pose2& robot, const std::vector<CubeRenderPose>& cubes) {
  EglContext::Current current(context_);
  GlState& g = *gl_;
  Vec3f up;
  CameraFrame(robot, image_.camera_position, image_.forward, up);
  const std::array<float, 16> view_projection = ViewProjection(image_.camera_position, image_.forward, up);

  glBindFramebuffer(GL_FRAMEBUFFER, g.framebuffer);
  glViewport(0, 0, kCameraWidth_px, kCameraHeight_px);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(g.program);
  glUniformMatrix4fv(g.view_projection_location, 1, GL_FALSE, view_projection.data());

  g.Draw(g.static_scene, {0, 0, 0, 0});
  g.Draw(g.robot,
         {static_cast<float>(robot.x_m), static_cast<float>(robot.y_m), 0.0f, static_cast<float>(robot.heading_rad)});
  g.instance_poses.clear();
  for (const CubeRenderPose& cube : cubes) {
    g.instance_poses.insert(g.instance_poses.end(),
                            {static_cast<float>(cube.pose.x_m), static_cast<float>(cube.pose.y_m),
                             static_cast<float>(cube.z_m), static_cast<float>(cube.pose.heading_rad)});
  }
  g.Draw(g.cubes, g.instance_poses);

  glReadPixels(0, 0, kCameraWidth_px, kCameraHeight_px, GL_RGBA, GL_FLOAT, g.readback.data());
  // OpenGL's first row is the bottom of the image.
  for (int row = 0; row < kCameraHeight_px; ++row) {
    const float* source =
        g.readback.data() + static_cast<std::size_t>(kCameraHeight_px - 1 - row) * kCameraWidth_px * 4;
    for (int col = 0; col < kCameraWidth_px; ++col) {
      const std::size_t index = static_cast<std::size_t>(row) * kCameraWidth_px + col;
      image_.points[index] = Vec3f{source[col * 4 + 0], source[col * 4 + 1], source[col * 4 + 2]};
      // The class is a small non-negative integer written as a float: adding a half and truncating
      // rounds it as lround does, without a libm call per pixel (1% of a step in perf).
      image_.classes[index] = static_cast<ObjectClass>(static_cast<int>(source[col * 4 + 3] + 0.5f));
    }
  }
  return image_;
}

}  // namespace sam::sim
