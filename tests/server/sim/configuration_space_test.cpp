// The configuration space on hand-built obstacles: the room shrunk by the robot's half width,
// obstacles dilated by its radius (6 px) and, for straight lines, by its half width (2 px), and
// the nearest free pixel.
#include "server/sim/configuration_space.h"

#include <gtest/gtest.h>

namespace sam::sim {
namespace {

int SquaredDistance(Pixel a, Pixel b) { return (a.row - b.row) * (a.row - b.row) + (a.col - b.col) * (a.col - b.col); }

class SmallEmptyRoom : public ::testing::Test {
 protected:
  // SmallEmpty's 1 x 0.5 m room: 184 x 232 px; shrunk by 0.03 m at each side it is rows
  // 70..113 and columns 70..161.
  MapGeometry geometry_{1.0, 0.5};
  ConfigurationSpace cspace_{geometry_, 1.0, 0.5};
  Pixel centre_{92, 116};
};

TEST(DiskOffsets, TheLatticePointsWithinTheRadius) {
  EXPECT_EQ(DiskOffsets(0), (std::vector<Pixel>{{0, 0}}));
  EXPECT_EQ(DiskOffsets(1).size(), 5u);
  EXPECT_EQ(DiskOffsets(2).size(), 13u);
  EXPECT_EQ(DiskOffsets(6).size(), 113u);
}

TEST_F(SmallEmptyRoom, FreeIsTheRoomShrunkByTheHalfWidth) {
  for (const Pixel inside : {Pixel{70, 70}, Pixel{113, 161}, centre_}) {
    EXPECT_TRUE(cspace_.IsFree(inside)) << inside.row << ", " << inside.col;
    EXPECT_TRUE(cspace_.InsideRoom(inside)) << inside.row << ", " << inside.col;
  }
  for (const Pixel outside : {Pixel{69, 70}, Pixel{70, 69}, Pixel{114, 161}, Pixel{113, 162}, Pixel{0, 0}}) {
    EXPECT_FALSE(cspace_.IsFree(outside)) << outside.row << ", " << outside.col;
    EXPECT_FALSE(cspace_.InsideRoom(outside)) << outside.row << ", " << outside.col;
  }
  EXPECT_TRUE(cspace_.IsFreeThin(Pixel{0, 0}));  // the thin space knows no room
}

TEST_F(SmallEmptyRoom, AnObstaclePixelTakesTheRobotsDiskAndTheThinDisk) {
  const std::uint64_t before = cspace_.version();
  EXPECT_TRUE(cspace_.AddOccupiedPixels({centre_}));
  EXPECT_EQ(cspace_.version(), before + 1);
  EXPECT_FALSE(cspace_.IsFree({92, 122}));  // 6 px
  EXPECT_TRUE(cspace_.IsFree({92, 123}));   // 7 px
  EXPECT_FALSE(cspace_.IsFree({96, 120}));  // 4, 4: within 6
  EXPECT_TRUE(cspace_.IsFree({97, 121}));   // 5, 5: beyond
  EXPECT_FALSE(cspace_.IsFreeThin({92, 118}));
  EXPECT_TRUE(cspace_.IsFreeThin({92, 119}));
  EXPECT_TRUE(cspace_.IsFreeThin({94, 118}));  // 2, 2: beyond 2 px
  // The same pixel again changes nothing.
  EXPECT_FALSE(cspace_.AddOccupiedPixels({centre_}));
  EXPECT_EQ(cspace_.version(), before + 1);
}

TEST_F(SmallEmptyRoom, AnObstacleOutsideTheRoomShrinksTheSpaceButNotTheThinSpace) {
  EXPECT_TRUE(cspace_.AddOccupiedPixels({{67, 116}}));  // 3 rows above the room
  EXPECT_FALSE(cspace_.IsFree({73, 116}));
  EXPECT_TRUE(cspace_.IsFree({74, 116}));
  EXPECT_TRUE(cspace_.IsFreeThin({67, 116}));
  EXPECT_TRUE(cspace_.IsFreeThin({69, 116}));
}

TEST_F(SmallEmptyRoom, ClearFreesTheRoomAgain) {
  cspace_.AddOccupiedPixels({centre_});
  const std::uint64_t before = cspace_.version();
  cspace_.Clear();
  EXPECT_EQ(cspace_.version(), before + 1);
  EXPECT_TRUE(cspace_.IsFree(centre_));
  EXPECT_TRUE(cspace_.IsFreeThin(centre_));
}

TEST_F(SmallEmptyRoom, TheNearestFreePixelIsTheClosestInEuclideanDistance) {
  EXPECT_EQ(cspace_.NearestFree(centre_), centre_);  // free already
  cspace_.AddOccupiedPixels({centre_});
  const Pixel nearest = cspace_.NearestFree(centre_);
  EXPECT_TRUE(cspace_.IsFree(nearest));
  EXPECT_EQ(SquaredDistance(nearest, centre_), 37);         // 1 and 6 px: the closest beyond the radius
  EXPECT_EQ(cspace_.NearestFree({0, 0}), (Pixel{70, 70}));  // the room's corner
  EXPECT_EQ(cspace_.NearestFree({92, 200}), (Pixel{92, 161}));
}

TEST(ConfigurationSpace, WithNoFreePixelTheNearestIsThePixelItself) {
  const MapGeometry geometry(0.06, 0.06);  // a room no wider than the robot
  const ConfigurationSpace cspace(geometry, 0.06, 0.06);
  const Pixel p{geometry.rows() / 2, geometry.cols() / 2};
  EXPECT_FALSE(cspace.IsFree(p));
  EXPECT_EQ(cspace.NearestFree(p), p);
}

}  // namespace
}  // namespace sam::sim
