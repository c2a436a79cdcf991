// The robot-centred, robot-aligned crop on hand-built maps: every crop pixel samples the global
// pixel its robot-frame offset lands on, rotated with the robot; off the map it reads the fill.
#include "server/sim/local_crop.h"

#include <gtest/gtest.h>

#include <numbers>

#include "server/sim/constants.h"

namespace sam::sim {
namespace {

constexpr int kCrop = kLocalMapSize_px;

// A map whose every pixel holds its own row-major index, so a sample says where it came from.
Grid<float> IndexMap(const MapGeometry& geometry) {
  Grid<float> map(geometry.rows(), geometry.cols());
  for (std::size_t k = 0; k < map.size(); ++k) map[k] = static_cast<float>(k);
  return map;
}

struct Rotation {
  double heading_rad;
  // The global (row, col) that crop pixel (i, j) samples, relative to the robot's pixel.
  Pixel (*expected_offset)(int i, int j);
};

class LocalCropRotation : public ::testing::TestWithParam<Rotation> {};

// Crop row 0 is 0.5 m ahead of the robot, crop column 95 0.5 m to its right; the crop centre
// (48, 48) is the robot. The robot stands at a pixel centre, so no sample falls on a pixel edge.
TEST_P(LocalCropRotation, EveryCropPixelSamplesTheGlobalPixelAtItsRotatedOffset) {
  const MapGeometry geometry(1.0, 0.5);  // 184 x 232 px
  const Pixel robot_pixel{geometry.rows() / 2, geometry.cols() / 2};
  const Vec2 robot = geometry.PixelCenter(robot_pixel);
  LocalCrop crop;
  crop.SetPose(geometry, Pose2{robot.x_m, robot.y_m, GetParam().heading_rad});
  const Grid<float> map = IndexMap(geometry);
  std::vector<float> sampled(kCrop * kCrop);
  crop.Sample(map, sampled.data());
  for (int i = 0; i < kCrop; ++i) {
    for (int j = 0; j < kCrop; ++j) {
      const Pixel offset = GetParam().expected_offset(i, j);
      const Pixel global{robot_pixel.row + offset.row, robot_pixel.col + offset.col};
      const std::int32_t index = global.row * geometry.cols() + global.col;
      ASSERT_EQ(crop.global_indices()[i * kCrop + j], index) << "crop pixel (" << i << ", " << j << ")";
      ASSERT_EQ(sampled[i * kCrop + j], map[index]) << "crop pixel (" << i << ", " << j << ")";
    }
  }
  EXPECT_EQ(crop.global_indices()[48 * kCrop + 48], robot_pixel.row * geometry.cols() + robot_pixel.col);
}

INSTANTIATE_TEST_SUITE_P(Headings, LocalCropRotation,
                         ::testing::Values(
                             // Facing +x: ahead (up the crop) is +x, i.e. the global columns to the right.
                             Rotation{0.0,
                                      [](int i, int j) {
                                        return Pixel{j - 48, 48 - i};
                                      }},
                             // Facing +y: the crop is the global map as drawn, north up.
                             Rotation{std::numbers::pi / 2,
                                      [](int i, int j) {
                                        return Pixel{i - 48, j - 48};
                                      }},
                             // Facing -x: the global map turned upside down and mirrored.
                             Rotation{std::numbers::pi,
                                      [](int i, int j) {
                                        return Pixel{48 - j, i - 48};
                                      }},
                             // Facing -y.
                             Rotation{-std::numbers::pi / 2, [](int i, int j) {
                                        return Pixel{48 - i, 48 - j};
                                      }}));

TEST(LocalCrop, AMarkedPixelAheadAppearsAboveTheCentreAndTurnsWithTheRobot) {
  const MapGeometry geometry(1.0, 0.5);
  const Pixel robot_pixel{geometry.rows() / 2, geometry.cols() / 2};
  const Vec2 robot = geometry.PixelCenter(robot_pixel);
  // 24 px (0.25 m) along +x from the robot.
  Grid<float> map(geometry.rows(), geometry.cols(), 0.0f);
  map(robot_pixel.row, robot_pixel.col + 24) = 7.0f;
  std::vector<float> sampled(kCrop * kCrop);
  auto only_marked_pixel = [&](double heading_rad) {
    LocalCrop crop;
    crop.SetPose(geometry, Pose2{robot.x_m, robot.y_m, heading_rad});
    crop.Sample(map, sampled.data());
    int count = 0;
    Pixel where{-1, -1};
    for (int k = 0; k < kCrop * kCrop; ++k) {
      if (sampled[k] == 7.0f) {
        ++count;
        where = {k / kCrop, k % kCrop};
      }
    }
    EXPECT_EQ(count, 1) << "heading " << heading_rad;
    return where;
  };
  EXPECT_EQ(only_marked_pixel(0.0), (Pixel{48 - 24, 48}));                   // straight ahead
  EXPECT_EQ(only_marked_pixel(std::numbers::pi / 2), (Pixel{48, 48 + 24}));  // to the right
  EXPECT_EQ(only_marked_pixel(std::numbers::pi), (Pixel{48 + 24, 48}));      // behind
}

TEST(LocalCrop, PixelsOffTheMapAreOutsideAndReadTheFillValue) {
  const MapGeometry geometry(0.0, 0.0);  // only the margin: 136 x 136 px
  ASSERT_EQ(geometry.cols(), 136);
  // 6 px from the map's right edge, facing it: crop rows 0..42 look past the edge.
  const Pixel robot_pixel{68, 130};
  const Vec2 robot = geometry.PixelCenter(robot_pixel);
  LocalCrop crop;
  crop.SetPose(geometry, Pose2{robot.x_m, robot.y_m, 0.0});
  const Grid<float> map(geometry.rows(), geometry.cols(), 0.5f);
  std::vector<float> sampled(kCrop * kCrop);
  crop.Sample(map, sampled.data(), -2.0f);
  for (int i = 0; i < kCrop; ++i) {
    for (int j = 0; j < kCrop; ++j) {
      const bool off_map = robot_pixel.col + 48 - i >= geometry.cols();
      const std::size_t k = static_cast<std::size_t>(i) * kCrop + j;
      ASSERT_EQ(crop.global_indices()[k] == LocalCrop::kOutside, off_map) << "crop pixel (" << i << ", " << j << ")";
      ASSERT_EQ(sampled[k], off_map ? -2.0f : 0.5f) << "crop pixel (" << i << ", " << j << ")";
    }
  }
  // The default fill is 0.
  crop.Sample(map, sampled.data());
  EXPECT_EQ(sampled[0], 0.0f);
  EXPECT_EQ(sampled[95 * kCrop], 0.5f);
}

}  // namespace
}  // namespace sam::sim
