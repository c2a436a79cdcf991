// The example bridge config of docs/ROBOT.md (robot_bridge/examples/) is one the bridge and its
// parts accept as written.
#include <gtest/gtest.h>

#include "robot_bridge/config/bridge_config.h"
#include "robot_bridge/robots/robot_config.h"
#include "robot_bridge/vision/camera_config.h"
#include "robot_bridge/vision/tag_layout.h"
#include "robot_bridge/vision/tracker_config.h"
#include "server/sim/config.h"
#include "server/sim/layout.h"

namespace sam::bridge {
namespace {

const std::filesystem::path kExamples = SAM_BRIDGE_EXAMPLES;

TEST(ExampleBridgeConfig, EverySectionParses) {
  const BridgeConfig config = LoadBridgeConfig(kExamples / "bridge.yaml");
  ASSERT_EQ(config.stations.size(), 1u);
  const StationConfig& station = config.stations.front();
  EXPECT_EQ(station.room, "SmallEmpty");
  const CameraConfig camera = ParseCameraConfig(station.camera, kExamples);
  EXPECT_EQ(camera.kind, CameraSourceKind::kDeviceIndex);
  EXPECT_EQ(camera.calibration_path, kExamples / "camera.yaml");
  const RobotConfig robot = ParseRobotConfig(station.robot, kExamples);
  EXPECT_EQ(robot.driver, RobotDriverKind::kVector);
  EXPECT_EQ(robot.name, "Vector-A1B2");
  EXPECT_DOUBLE_EQ(ParseTrackerOptions(station.tracking).detector.decimate, 2.0);
  EXPECT_DOUBLE_EQ(station.timing.pose_timeout_s, 0.5);
}

TEST(ExampleBridgeConfig, TheCornerTagsLieInsideTheRoomAndClearOfTheReceptacle) {
  const TagLayout layout = LoadTagLayout(kExamples / "tags.yaml");
  const sim::EnvConfig room = sim::PresetConfig("SmallEmpty");
  const sim::Vec2 receptacle = sim::ReceptacleCenter(room.room_length, room.room_width);
  ASSERT_EQ(layout.corners.size(), 4u);
  for (const CornerTag& corner : layout.corners) {
    EXPECT_LT(std::abs(corner.center_m.x_m) + corner.size_m / 2, room.room_length / 2) << corner.id;
    EXPECT_LT(std::abs(corner.center_m.y_m) + corner.size_m / 2, room.room_width / 2) << corner.id;
    EXPECT_GT(sim::Distance(corner.center_m, receptacle), 0.075 + corner.size_m) << corner.id;
  }
  EXPECT_EQ(layout.cubes.ids.size(), static_cast<std::size_t>(room.num_cubes));
}

}  // namespace
}  // namespace sam::bridge
