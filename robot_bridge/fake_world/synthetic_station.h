// A whole make-believe station for a simulated room: a camera over it (intrinsics with a webcam's
// lens distortion, a pose a metre above the room's centre, an image big enough to see the room at
// about 1000 px per metre) and a tag layout (corner tags on the floor clear of the receptacle, a tag
// on the robot, one per cube). What the fake world renders with SyntheticTabletopCamera and tracks.
#pragma once

#include "robot_bridge/fake_world/synthetic_tabletop_camera.h"
#include "robot_bridge/vision/camera_intrinsics.h"
#include "robot_bridge/vision/camera_pose.h"
#include "robot_bridge/vision/scene_tracker.h"
#include "robot_bridge/vision/tag_layout.h"

namespace sam::bridge {

struct SyntheticStation {
  CameraIntrinsics intrinsics;
  CameraPose pose;
  TabletopRoom room;
  TagLayout layout;  // corners 0-3, robot 4, cubes 5 .. 5 + num_cubes - 1
  ReceptacleRegion receptacle;
};

inline constexpr int kSyntheticRobotTagId = 4;
inline constexpr int kSyntheticFirstCubeTagId = 5;

// Asserts 1 <= num_cubes <= 500 and a room of at least 0.3 m a side.
SyntheticStation MakeSyntheticStation(const TabletopRoom& room, int num_cubes, double robot_height_m = 0.07,
                                      double cube_height_m = 0.044);

}  // namespace sam::bridge
