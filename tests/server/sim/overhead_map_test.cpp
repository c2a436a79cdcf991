#include "server/sim/overhead_map.h"

#include <gtest/gtest.h>

#include "server/sim/configuration_space.h"
#include "tests/server/sim/scenes.h"

namespace sam::sim {
namespace {

float ClassValue(ObjectClass object_class) { return static_cast<float>(static_cast<int>(object_class) / 8.0); }

TEST(OverheadMap, OneViewOfAKnownSceneHoldsTheRightClasses) {
  const Pose2 robot{-0.3, 0.0, 0.0};
  const RoomLayout layout = testing::EmptyRoom(robot, {}, {testing::Column(0.0, 0.0)});
  Camera camera;
  camera.SetStaticScene(layout);
  const CameraImage& image = camera.Render(robot, {CubeRenderPose{Pose2{-0.15, 0.1, 0.0}, kCubeWidth_m / 2}});
  const MapGeometry geometry(layout.room_length_m, layout.room_width_m);
  EXPECT_EQ(geometry.rows(), 184);  // 2 * ceil((48 + 96 sqrt 2) / 2)
  EXPECT_EQ(geometry.cols(), 232);
  OverheadMap maps(geometry);
  std::vector<Pixel> newly_occupied;
  maps.Integrate(image, newly_occupied);

  // The column's face (the camera, 7 cm up, cannot see its 10 cm top) shares its pixels with the
  // floor just in front of it, and the lowest point wins, as in the authors' maps: floor there, but
  // occupied. The cube's top (its centre's pixel holds no floor point), the floor between, and
  // unseen space.
  EXPECT_EQ(maps.overhead()(geometry.PositionToPixel({-0.049, 0.0})), ClassValue(ObjectClass::kFloor));
  EXPECT_EQ(maps.overhead()(geometry.PositionToPixel({-0.049, 0.03})), ClassValue(ObjectClass::kFloor));
  EXPECT_EQ(maps.overhead()(geometry.PositionToPixel({0.0, 0.0})), 0.0f) << "the column hides what is behind it";
  EXPECT_EQ(maps.overhead()(geometry.PositionToPixel({-0.15, 0.1})), ClassValue(ObjectClass::kCube));
  EXPECT_EQ(maps.overhead()(geometry.PositionToPixel({-0.15, -0.05})), ClassValue(ObjectClass::kFloor));
  EXPECT_EQ(maps.overhead()(geometry.PositionToPixel({-0.45, 0.0})), 0.0f) << "behind the robot is unobserved";
  EXPECT_EQ(maps.occupancy()(geometry.PositionToPixel({-0.049, 0.0})), 1);
  EXPECT_EQ(maps.occupancy()(geometry.PositionToPixel({-0.15, 0.1})), 0) << "cubes are not obstacles";
  EXPECT_FALSE(newly_occupied.empty());

  // A second identical view adds no occupied pixels.
  std::vector<Pixel> again;
  maps.Integrate(image, again);
  EXPECT_TRUE(again.empty());

  ConfigurationSpace cspace(geometry, layout.room_length_m, layout.room_width_m);
  EXPECT_TRUE(cspace.IsFree(geometry.PositionToPixel({-0.1, 0.0})));
  EXPECT_TRUE(cspace.AddOccupiedPixels(newly_occupied));
  // Seen column face at x = -0.05; dilated by 6 px (6.25 cm): x = -0.09 blocked, -0.12 free.
  EXPECT_FALSE(cspace.IsFree(geometry.PositionToPixel({-0.09, 0.0})));
  EXPECT_TRUE(cspace.IsFree(geometry.PositionToPixel({-0.12, 0.0})));
  EXPECT_FALSE(cspace.IsFreeThin(geometry.PositionToPixel({-0.06, 0.0})));
  EXPECT_TRUE(cspace.IsFreeThin(geometry.PositionToPixel({-0.09, 0.0})));
  EXPECT_FALSE(cspace.IsFree(geometry.PositionToPixel({-0.48, 0.0}))) << "outside the room shrunk by the half width";
  EXPECT_TRUE(cspace.IsFree(geometry.PositionToPixel({-0.45, 0.0}))) << "unknown space is free";
  const Pixel blocked = geometry.PositionToPixel({-0.08, 0.0});
  const Pixel nearest = cspace.NearestFree(blocked);
  EXPECT_TRUE(cspace.IsFree(nearest));
  EXPECT_EQ(nearest, (Pixel{blocked.row, blocked.col - 4})) << "straight away from the column face";
}

TEST(OverheadMap, APixelShowsTheClassOfTheLowestPointOfTheLatestViewThere) {
  const MapGeometry geometry(1.0, 0.5);
  OverheadMap maps(geometry);
  std::vector<Pixel> newly_occupied;
  // A cube's face and the floor in front of it in one map pixel, the floor's point between two of
  // the face's: the lowest is what the authors' code writes last (points sorted by falling height).
  const Vec2 where{0.102, 0.046};
  CameraImage face_and_floor;
  face_and_floor.points = {Vec3f{0.101f, 0.045f, 0.02f}, Vec3f{0.102f, 0.046f, 0.0f}, Vec3f{0.103f, 0.047f, 0.03f}};
  face_and_floor.classes = {ObjectClass::kCube, ObjectClass::kFloor, ObjectClass::kCube};
  for (const Vec3f& point : face_and_floor.points)
    ASSERT_EQ(geometry.PositionToPixel({point.x, point.y}), geometry.PositionToPixel(where));
  maps.Integrate(face_and_floor, newly_occupied);
  EXPECT_EQ(maps.overhead()(geometry.PositionToPixel(where)), ClassValue(ObjectClass::kFloor));

  // A later view overwrites the pixels it sees, whatever they held.
  CameraImage cube_top;
  cube_top.points = {Vec3f{0.102f, 0.046f, 0.044f}};
  cube_top.classes = {ObjectClass::kCube};
  maps.Integrate(cube_top, newly_occupied);
  EXPECT_EQ(maps.overhead()(geometry.PositionToPixel(where)), ClassValue(ObjectClass::kCube));
  EXPECT_TRUE(newly_occupied.empty()) << "no obstacle point was seen";
}

TEST(ConfigurationSpace, RoomMaskMatchesTheShrunkRoom) {
  const MapGeometry geometry(1.0, 0.5);
  ConfigurationSpace cspace(geometry, 1.0, 0.5);
  int free_pixels = 0;
  for (int r = 0; r < geometry.rows(); ++r) {
    for (int c = 0; c < geometry.cols(); ++c) free_pixels += cspace.IsFree({r, c}) ? 1 : 0;
  }
  EXPECT_EQ(free_pixels, 44 * 92);  // 2 ceil(0.44*96/2) x 2 ceil(0.94*96/2)
}

}  // namespace
}  // namespace sam::sim
