#include "robot_bridge/fake_world/synthetic_station.h"

#include <gtest/gtest.h>

#include <random>

#include "robot_bridge/vision/scene_tracker.h"

namespace sam::bridge {
namespace {

struct RoomCase {
  const char* name;
  TabletopRoom room;
  int num_cubes;
};

class SyntheticStationTest : public testing::TestWithParam<RoomCase> {};

// The fake world's whole camera path: a full table rendered and tracked, every pose on the mark.
TEST_P(SyntheticStationTest, EveryCubeAndTheRobotAreTrackedWithinTwoMillimetres) {
  const RoomCase& room_case = GetParam();
  const SyntheticStation station = MakeSyntheticStation(room_case.room, room_case.num_cubes);
  SyntheticTabletopCamera camera(station.intrinsics, station.pose, station.room, station.layout);
  TrackerOptions options;
  options.receptacle = station.receptacle;
  SceneTracker tracker(station.layout, station.intrinsics, options);

  std::mt19937_64 random(3);
  const double hx = room_case.room.length_m / 2 - 0.05, hy = room_case.room.width_m / 2 - 0.05;
  std::uniform_real_distribution<double> x(-hx, hx), y(-hy, hy), heading(-3.14159, 3.14159);
  const sim::Pose2 robot{0.0, 0.0, heading(random)};
  std::map<int, sim::Pose2> cubes;
  for (int id : station.layout.cubes.ids) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const sim::Pose2 cube{x(random), y(random), heading(random)};
      bool clear =
          sim::Distance(cube.position(), robot.position()) > 0.1 && !station.receptacle.Contains(cube.position());
      for (const CornerTag& corner : station.layout.corners)
        clear = clear && sim::Distance(cube.position(), corner.center_m) > 0.08;
      for (const auto& [other, pose] : cubes) clear = clear && sim::Distance(cube.position(), pose.position()) > 0.07;
      if (clear) {
        cubes.emplace(id, cube);
        break;
      }
    }
  }
  ASSERT_EQ(static_cast<int>(cubes.size()), room_case.num_cubes);
  TrackedScene scene;
  for (int frame = 0; frame < 2; ++frame) scene = tracker.Update(camera.Render(robot, cubes), frame / 30.0);
  EXPECT_TRUE(scene.room_frame_problem.empty()) << scene.room_frame_problem;
  ASSERT_TRUE(scene.robot.has_value());
  EXPECT_LT(sim::Distance(scene.robot->position(), robot.position()), 0.002);
  EXPECT_LT(std::abs(sim::HeadingDifference(scene.robot->heading_rad, robot.heading_rad)), 0.0175);
  ASSERT_EQ(scene.cubes.size(), cubes.size());
  for (const auto& [id, truth] : cubes) {
    EXPECT_LT(sim::Distance(scene.cubes.at(id).position(), truth.position()), 0.002) << "cube " << id;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Rooms, SyntheticStationTest,
    testing::Values(RoomCase{"SmallEmpty", TabletopRoom{}, 10},
                    RoomCase{"Large",
                             TabletopRoom{.length_m = 1.0, .width_m = 1.0, .receptacle_center_m = {0.425, 0.425}}, 20}),
    [](const testing::TestParamInfo<RoomCase>& info) { return std::string(info.param.name); });

TEST(SyntheticStationLayoutTest, CornerTagsKeepOutOfTheReceptacleAndIdsAreDistinct) {
  const SyntheticStation station = MakeSyntheticStation(TabletopRoom{}, 10);
  ASSERT_EQ(station.layout.corners.size(), 4u);
  for (const CornerTag& corner : station.layout.corners) {
    EXPECT_FALSE(station.receptacle.Contains(corner.center_m)) << "corner " << corner.id;
  }
  EXPECT_EQ(station.layout.robot.id, kSyntheticRobotTagId);
  EXPECT_EQ(station.layout.cubes.ids.front(), kSyntheticFirstCubeTagId);
  EXPECT_EQ(station.layout.cubes.ids.size(), 10u);
  EXPECT_EQ(station.intrinsics.image_size, cv::Size(1232, 720));
}

}  // namespace
}  // namespace sam::bridge
