#include "robot_bridge/fake_world/synthetic_station.h"

#include <cassert>
#include <cmath>

namespace sam::bridge {
namespace {

constexpr double kCameraHeight_m = 1.0;
constexpr double kFloorPixelsPerMetre = 1000.0;
constexpr double kViewMargin_m = 0.08;  // seen around the walls
constexpr double kCornerTag_m = 0.06;
constexpr double kCornerInset_m = 0.06;  // corner tag centre from the walls
constexpr double kRobotTag_m = 0.04;
constexpr double kCubeTag_m = 0.032;

int RoundUpTo16(double pixels) { return 16 * static_cast<int>(std::ceil(pixels / 16)); }

}  // namespace

SyntheticStation MakeSyntheticStation(const TabletopRoom& room, int num_cubes, double robot_height_m,
                                      double cube_height_m) {
  assert(num_cubes >= 1 && num_cubes <= 500);
  assert(room.length_m >= 0.3 && room.width_m >= 0.3);
  SyntheticStation station;
  station.room = room;
  const double seen_x = room.length_m + 2 * (room.wall_thickness_m + kViewMargin_m);
  const double seen_y = room.width_m + 2 * (room.wall_thickness_m + kViewMargin_m);
  const cv::Size image(RoundUpTo16(seen_x * kFloorPixelsPerMetre), RoundUpTo16(seen_y * kFloorPixelsPerMetre));
  station.intrinsics = CameraIntrinsics::Pinhole(kFloorPixelsPerMetre * kCameraHeight_m, image);
  // A common webcam's barrel distortion; it pulls the room's edges inwards, so the room stays in view.
  station.intrinsics.distortion_coefficients = (cv::Mat_<double>(1, 5) << -0.12, 0.03, 0.0004, -0.0003, 0.0);
  station.pose = LookAt({0.01, -0.015, kCameraHeight_m}, {0.0, 0.0, 0.0}, {0.02, 1.0, 0.0});

  const double x = room.length_m / 2 - kCornerInset_m, y = room.width_m / 2 - kCornerInset_m;
  // The +x+y corner is the receptacle's: its tag moves along the wall, out of the cubes' way.
  const double receptacle_left = room.receptacle_center_m.x_m - room.receptacle_width_m / 2;
  station.layout.corners = {{0, kCornerTag_m, {-x, -y}, 0.0},
                            {1, kCornerTag_m, {x, -y}, 0.0},
                            {2, kCornerTag_m, {receptacle_left - kCornerInset_m, y}, 0.0},
                            {3, kCornerTag_m, {-x, y}, 0.0}};
  station.layout.robot = {kSyntheticRobotTagId, kRobotTag_m, robot_height_m, {0.0, 0.0}, 0.0};
  station.layout.cubes.size_m = kCubeTag_m;
  station.layout.cubes.height_m = cube_height_m;
  for (int i = 0; i < num_cubes; ++i) station.layout.cubes.ids.push_back(kSyntheticFirstCubeTagId + i);
  station.receptacle = {room.receptacle_center_m, room.receptacle_width_m / 2, room.receptacle_width_m / 2};
  return station;
}

}  // namespace sam::bridge
