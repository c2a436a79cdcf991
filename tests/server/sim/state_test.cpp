// The state channels on hand-built maps: which channels each config asks for, in which order,
// and their values for a robot at a known pose.
#include "server/sim/state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "server/sim/camera.h"
#include "server/sim/constants.h"

namespace sam::sim {
namespace {

constexpr int kCrop = kLocalMapSize_px;

// Every shortest-path and distance channel is metres over the crop diagonal (sqrt(2) m) times
// its scale.
const double kCropDiagonal_m = std::sqrt(2.0) * kLocalMapWidth_m;

EnvConfig OnlyTheMapAndRobotChannels() {
  EnvConfig config;
  config.use_shortest_path_channel = false;
  config.use_shortest_path_to_receptacle_channel = false;
  config.use_distance_to_receptacle_channel = false;
  config.use_position_channel = false;
  return config;
}

// A small room's global map, the robot at the centre of its middle pixel (so that no sample
// falls on a pixel edge) and the pixel 24 px (0.25 m) along +x from it.
struct Room {
  MapGeometry geometry{1.0, 0.5};
  Pixel robot_pixel{geometry.rows() / 2, geometry.cols() / 2};
  Vec2 robot = geometry.PixelCenter(robot_pixel);
  Pixel east_pixel{robot_pixel.row, robot_pixel.col + 24};
  Vec2 east = geometry.PixelCenter(east_pixel);
};

// The overhead map after one view that saw a single point of `object_class` at `where`.
OverheadMap MapWithOnePoint(const MapGeometry& geometry, Vec2 where, ObjectClass object_class) {
  OverheadMap maps(geometry);
  CameraImage image;
  image.width = 1;
  image.height = 1;
  image.points = {Vec3f{static_cast<float>(where.x_m), static_cast<float>(where.y_m), 0.02f}};
  image.classes = {object_class};
  std::vector<Pixel> newly_occupied;
  maps.Integrate(image, newly_occupied);
  return maps;
}

// The state for a robot at `robot` in `room`, with nothing seen yet.
Observation StateOnAnEmptyMap(const EnvConfig& config, const Room& room, const Pose2& robot,
                              const ShortestPathField* from_robot = nullptr,
                              const ShortestPathField* to_receptacle = nullptr) {
  StateBuilder builder(config, room.geometry, room.east);
  const OverheadMap maps(room.geometry);
  Observation state;
  builder.Build(robot, maps, from_robot, to_receptacle, state);
  return state;
}

TEST(StateChannels, TheConfigChoosesTheChannelsAndTheirOrder) {
  EXPECT_EQ(ChannelNames(EnvConfig{}), (std::vector<std::string>{"overhead_map", "robot", "shortest_path_from_robot",
                                                                 "shortest_path_to_receptacle"}));
  EXPECT_EQ(ChannelNames(OnlyTheMapAndRobotChannels()), (std::vector<std::string>{"overhead_map", "robot"}));
  EnvConfig every = EnvConfig{};
  every.use_distance_to_receptacle_channel = true;
  every.use_position_channel = true;
  EXPECT_EQ(ChannelNames(every), (std::vector<std::string>{"overhead_map", "robot", "shortest_path_from_robot",
                                                           "shortest_path_to_receptacle", "distance_to_receptacle",
                                                           "position_x", "position_y"}));
  // The steering baseline: Euclidean distance and position instead of shortest paths.
  EnvConfig steering = OnlyTheMapAndRobotChannels();
  steering.use_distance_to_receptacle_channel = true;
  steering.use_position_channel = true;
  EXPECT_EQ(ChannelNames(steering),
            (std::vector<std::string>{"overhead_map", "robot", "distance_to_receptacle", "position_x", "position_y"}));
}

TEST(StateChannels, TheBuiltStateHasOneChannelPerNameOf96By96) {
  const Room room;
  EnvConfig steering = OnlyTheMapAndRobotChannels();
  steering.use_distance_to_receptacle_channel = true;
  steering.use_position_channel = true;
  const Observation state = StateOnAnEmptyMap(steering, room, Pose2{room.robot.x_m, room.robot.y_m, 0.0});
  EXPECT_EQ(state.channels, 5);
  EXPECT_EQ(state.height, kCrop);
  EXPECT_EQ(state.width, kCrop);
  EXPECT_EQ(state.data.size(), 5u * kCrop * kCrop);
}

TEST(StateChannels, TheOverheadChannelShowsAPointAheadAboveTheCentreAndTurnsWithTheRobot) {
  const Room room;
  const OverheadMap maps = MapWithOnePoint(room.geometry, room.east, ObjectClass::kCube);
  StateBuilder builder(OnlyTheMapAndRobotChannels(), room.geometry, room.east);
  Observation state;
  builder.Build(Pose2{room.robot.x_m, room.robot.y_m, 0.0}, maps, nullptr, nullptr, state);
  const float cube = static_cast<float>(static_cast<int>(ObjectClass::kCube) / kMaxClass);  // 0.5
  EXPECT_EQ(state.at(0, 48 - 24, 48), cube);  // facing +x, the point is straight ahead
  EXPECT_EQ(state.at(0, 48, 48), 0.0f);       // unobserved
  builder.Build(Pose2{room.robot.x_m, room.robot.y_m, std::numbers::pi / 2}, maps, nullptr, nullptr, state);
  EXPECT_EQ(state.at(0, 48, 48 + 24), cube);  // facing +y, it is to the right
  EXPECT_EQ(state.at(0, 48 - 24, 48), 0.0f);
  float total = 0.0f;
  for (int k = 0; k < kCrop * kCrop; ++k) total += state.data[k];
  EXPECT_EQ(total, cube);  // one pixel seen, nothing else
}

TEST(StateChannels, TheRobotChannelIsTheFootprintDiskAtTheCentreWhateverThePose) {
  const std::vector<float>& disk = RobotChannel();
  ASSERT_EQ(disk.size(), static_cast<std::size_t>(kCrop * kCrop));
  // 2 * 0.0639 m * 96 px/m: a 12 px disk around the crop centre (48, 48), pixels 42..53.
  auto at = [&](int i, int j) { return disk[static_cast<std::size_t>(i) * kCrop + j]; };
  EXPECT_EQ(at(48, 48), 1.0f);
  EXPECT_EQ(at(47, 47), 1.0f);
  EXPECT_EQ(at(42, 47), 1.0f);
  EXPECT_EQ(at(53, 48), 1.0f);
  EXPECT_EQ(at(41, 48), 0.0f);
  EXPECT_EQ(at(54, 48), 0.0f);
  EXPECT_EQ(at(42, 42), 0.0f);  // the square's corner is outside the disk
  int area = 0;
  for (int i = 0; i < kCrop; ++i) {
    for (int j = 0; j < kCrop; ++j) {
      area += at(i, j) == 1.0f;
      EXPECT_EQ(at(i, j), at(95 - i, 95 - j)) << "not symmetric about the centre at (" << i << ", " << j << ")";
    }
  }
  EXPECT_NEAR(area, std::numbers::pi * 6 * 6, 12);
  const Room room;
  const Observation state =
      StateOnAnEmptyMap(OnlyTheMapAndRobotChannels(), room, Pose2{room.robot.x_m, room.robot.y_m, 1.0});
  EXPECT_TRUE(std::equal(disk.begin(), disk.end(), state.data.begin() + kCrop * kCrop));
}

TEST(StateChannels, ShortestPathChannelsAreMetresOverTheDiagonalTimesTheScaleFromTheirMinimum) {
  const Room room;
  const Grid<std::uint8_t> free(room.geometry.rows(), room.geometry.cols(), 1);
  ShortestPathField from_robot, to_receptacle;
  from_robot.Compute(free, room.robot_pixel);
  to_receptacle.Compute(free, room.east_pixel);
  EnvConfig config = OnlyTheMapAndRobotChannels();
  config.use_shortest_path_channel = true;
  config.use_shortest_path_to_receptacle_channel = true;
  config.shortest_path_channel_scale = 0.5;
  const Observation state =
      StateOnAnEmptyMap(config, room, Pose2{room.robot.x_m, room.robot.y_m, 0.0}, &from_robot, &to_receptacle);
  ASSERT_EQ(state.channels, 4);
  const double per_px = 0.5 / (kPixelsPerMeter * kCropDiagonal_m);
  // From the robot: 0 at the centre, 24 px straight ahead, 10 diagonal steps of sqrt(2) px.
  EXPECT_FLOAT_EQ(state.at(2, 48, 48), 0.0f);
  EXPECT_FLOAT_EQ(state.at(2, 48 - 24, 48), static_cast<float>(24 * per_px));
  EXPECT_NEAR(state.at(2, 48 - 10, 48 + 10), 10 * std::sqrt(2.0) * per_px, 1e-6);  // float sums of sqrt(2)
  // To the receptacle 24 px ahead: 0 there (the minimum), 24 px at the robot, 48 px behind it.
  EXPECT_FLOAT_EQ(state.at(3, 48 - 24, 48), 0.0f);
  EXPECT_FLOAT_EQ(state.at(3, 48, 48), static_cast<float>(24 * per_px));
  EXPECT_FLOAT_EQ(state.at(3, 48 + 24, 48), static_cast<float>(48 * per_px));
}

TEST(StateChannels, UnreachablePixelsReadZeroInAShortestPathChannel) {
  const Room room;
  // Free only along the robot's row: everything off it is unreachable.
  Grid<std::uint8_t> free(room.geometry.rows(), room.geometry.cols(), 0);
  for (int col = 0; col < room.geometry.cols(); ++col) free(room.robot_pixel.row, col) = 1;
  ShortestPathField from_robot;
  from_robot.Compute(free, room.robot_pixel);
  EnvConfig config = OnlyTheMapAndRobotChannels();
  config.use_shortest_path_channel = true;
  const Observation state = StateOnAnEmptyMap(config, room, Pose2{room.robot.x_m, room.robot.y_m, 0.0}, &from_robot);
  const double per_px = 0.25 / (kPixelsPerMeter * kCropDiagonal_m);
  // Facing +x the free row is the crop's centre column.
  EXPECT_FLOAT_EQ(state.at(2, 48 - 30, 48), static_cast<float>(30 * per_px));
  EXPECT_FLOAT_EQ(state.at(2, 48 + 30, 48), static_cast<float>(30 * per_px));
  EXPECT_EQ(state.at(2, 48 - 30, 47), 0.0f);
  EXPECT_EQ(state.at(2, 10, 80), 0.0f);
}

TEST(StateChannels, TheEuclideanDistanceToTheReceptacleIsZeroAtItAndScaledElsewhere) {
  const Room room;
  EnvConfig config = OnlyTheMapAndRobotChannels();
  config.use_distance_to_receptacle_channel = true;
  config.distance_to_receptacle_channel_scale = 0.25;
  const Observation state = StateOnAnEmptyMap(config, room, Pose2{room.robot.x_m, room.robot.y_m, 0.0});
  ASSERT_EQ(state.channels, 3);
  const double per_m = 0.25 / kCropDiagonal_m;
  EXPECT_FLOAT_EQ(state.at(2, 48 - 24, 48), 0.0f);                                   // the receptacle, straight ahead
  EXPECT_FLOAT_EQ(state.at(2, 48, 48), static_cast<float>(0.25 * per_m));            // the robot, 0.25 m from it
  EXPECT_FLOAT_EQ(state.at(2, 48 - 24, 48 + 24), static_cast<float>(0.25 * per_m));  // 0.25 m to its right
  EXPECT_FLOAT_EQ(state.at(2, 48 + 24, 48), static_cast<float>(0.5 * per_m));        // behind the robot
}

TEST(StateChannels, PositionChannelsAreTheRobotFrameOffsetsTimesTheScaleAtAnyPose) {
  const Room room;
  EnvConfig config = OnlyTheMapAndRobotChannels();
  config.use_position_channel = true;
  config.position_channel_scale = 0.5;
  const Observation state = StateOnAnEmptyMap(config, room, Pose2{0.2, -0.1, 2.0});
  ASSERT_EQ(state.channels, 4);
  // Channel 2: metres to the right (-0.5 at column 0), channel 3: metres ahead (0.5 at row 0).
  EXPECT_FLOAT_EQ(state.at(2, 0, 0), -0.25f);
  EXPECT_FLOAT_EQ(state.at(3, 0, 0), 0.25f);
  EXPECT_FLOAT_EQ(state.at(2, 48, 48), 0.0f);
  EXPECT_FLOAT_EQ(state.at(3, 48, 48), 0.0f);
  EXPECT_FLOAT_EQ(state.at(2, 24, 72), 0.125f);
  EXPECT_FLOAT_EQ(state.at(3, 24, 72), 0.125f);
}

}  // namespace
}  // namespace sam::sim
