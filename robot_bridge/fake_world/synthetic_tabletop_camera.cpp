#include "robot_bridge/fake_world/synthetic_tabletop_camera.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "robot_bridge/vision/room_frame.h"

namespace sam::bridge {
namespace {

const cv::Scalar kBackground(60, 62, 66);
const cv::Scalar kFloor(168, 186, 200);
const cv::Scalar kReceptacle(120, 190, 125);
const cv::Scalar kWallTop(215, 215, 212);
const cv::Scalar kWallSide(150, 152, 150);
const cv::Scalar kCubeSide(40, 150, 215);
const cv::Scalar kCubeTop(60, 180, 235);
const cv::Scalar kRobotSide(35, 35, 38);
const cv::Scalar kRobotTop(55, 55, 60);

cv::Point3d At(const sim::Pose2& pose, double forward_m, double left_m, double z_m) {
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  return {pose.x_m + c * forward_m - s * left_m, pose.y_m + s * forward_m + c * left_m, z_m};
}

}  // namespace

SyntheticTabletopCamera::SyntheticTabletopCamera(const CameraIntrinsics& intrinsics, const CameraPose& pose,
                                                 const TabletopRoom& room, const TagLayout& layout,
                                                 const SyntheticCameraOptions& options)
    : pose_(pose),
      room_(room),
      layout_(layout),
      options_(options),
      family_(layout.family),
      renderer_(intrinsics, options.supersample),
      rng_(options.seed) {
  auto keep = [&](int id) { tag_images_.emplace(id, family_.TagImage(id)); };
  for (const CornerTag& corner : layout_.corners) keep(corner.id);
  keep(layout_.robot.id);
  for (int id : layout_.cubes.ids) keep(id);
}

void SyntheticTabletopCamera::DrawTag(int id, double size_m, const sim::Pose2& pose, double height_m) {
  const cv::Mat& image = tag_images_.at(id);
  // The declared size is the black square's; the pattern's white border lies outside it.
  const double texel_m = size_m / family_.width_at_border_bits();
  const double half_m = texel_m * image.cols / 2;
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  const cv::Vec3d along(c * texel_m, s * texel_m, 0);  // printed left to right
  const cv::Vec3d down(s * texel_m, -c * texel_m, 0);  // printed top to bottom
  const cv::Point3d top_left = At(pose, -half_m, half_m, height_m);
  renderer_.DrawTexture(image, top_left, along, down);
}

void SyntheticTabletopCamera::DrawBox(const sim::Pose2& pose, double length_m, double width_m, double height_m,
                                      const cv::Scalar& side_bgr, const cv::Scalar& top_bgr) {
  const double hl = length_m / 2, hw = width_m / 2;
  const std::array<std::pair<double, double>, 4> footprint = {{{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}}};
  const cv::Point3d eye = [&] {
    const cv::Vec3d e = -(pose_.rotation.t() * pose_.translation_m);
    return cv::Point3d(e[0], e[1], e[2]);
  }();
  for (int k = 0; k < 4; ++k) {
    const auto [f0, l0] = footprint[k];
    const auto [f1, l1] = footprint[(k + 1) % 4];
    const cv::Point3d a = At(pose, f0, l0, 0), b = At(pose, f1, l1, 0);
    const cv::Point3d middle = (a + b) * 0.5;
    const cv::Point3d centre = At(pose, 0, 0, 0);
    const cv::Point3d outward = middle - centre;
    const cv::Point3d to_eye = eye - middle;
    if (outward.x * to_eye.x + outward.y * to_eye.y <= 0) continue;
    renderer_.FillConvexPolygon({a, b, cv::Point3d(b.x, b.y, height_m), cv::Point3d(a.x, a.y, height_m)}, side_bgr);
  }
  std::vector<cv::Point3d> top;
  for (const auto& [f, l] : footprint) top.push_back(At(pose, f, l, height_m));
  renderer_.FillConvexPolygon(top, top_bgr);
}

cv::Mat SyntheticTabletopCamera::Render(const std::optional<sim::Pose2>& robot,
                                        const std::map<int, sim::Pose2>& cubes) {
  renderer_.Begin(pose_, kBackground);
  const double hx = room_.length_m / 2, hy = room_.width_m / 2;
  renderer_.FillConvexPolygon({{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}}, kFloor);
  const double hr = room_.receptacle_width_m / 2;
  const sim::Vec2 r = room_.receptacle_center_m;
  renderer_.FillConvexPolygon({{r.x_m - hr, r.y_m - hr, 0},
                               {r.x_m + hr, r.y_m - hr, 0},
                               {r.x_m + hr, r.y_m + hr, 0},
                               {r.x_m - hr, r.y_m + hr, 0}},
                              kReceptacle);
  for (const CornerTag& corner : layout_.corners) {
    DrawTag(corner.id, corner.size_m, {corner.center_m.x_m, corner.center_m.y_m, corner.rotation_rad}, 0.0);
  }
  const double t = room_.wall_thickness_m;
  const sim::Pose2 walls[4] = {{0, hy + t / 2, 0}, {0, -hy - t / 2, 0}, {hx + t / 2, 0, 0}, {-hx - t / 2, 0, 0}};
  for (int k = 0; k < 4; ++k) {
    const bool along_x = k < 2;
    DrawBox(walls[k], along_x ? room_.length_m + 2 * t : t, along_x ? t : room_.width_m, room_.wall_height_m, kWallSide,
            kWallTop);
  }

  struct Thing {
    double distance_m;
    int cube_id;  // -1: the robot
    sim::Pose2 pose;
  };
  const cv::Vec3d eye = -(pose_.rotation.t() * pose_.translation_m);
  std::vector<Thing> things;
  auto distance = [&](const sim::Pose2& p) { return std::hypot(p.x_m - eye[0], p.y_m - eye[1]); };
  if (robot) things.push_back({distance(*robot), -1, *robot});
  for (const auto& [id, pose] : cubes) {
    assert(layout_.IsCube(id));
    things.push_back({distance(pose), id, pose});
  }
  std::sort(things.begin(), things.end(), [](const Thing& a, const Thing& b) { return a.distance_m > b.distance_m; });
  for (const Thing& thing : things) {
    if (thing.cube_id < 0) {
      DrawBox(thing.pose, options_.robot_length_m, options_.robot_width_m, layout_.robot.height_m, kRobotSide,
              kRobotTop);
      DrawTag(layout_.robot.id, layout_.robot.size_m, TagPoseOnRobot(thing.pose, layout_.robot),
              layout_.robot.height_m);
    } else {
      DrawBox(thing.pose, options_.cube_side_m, options_.cube_side_m, layout_.cubes.height_m, kCubeSide, kCubeTop);
      DrawTag(thing.cube_id, layout_.cubes.size_m, thing.pose, layout_.cubes.height_m);
    }
  }
  return renderer_.Finish(options_.blur_sigma_px, options_.noise_std, rng_);
}

}  // namespace sam::bridge
