#include "robot_bridge/vision/corner_tag_average.h"

#include <gtest/gtest.h>

namespace sam::bridge {
namespace {

TagDetection Square(int id, cv::Point2d offset) {
  TagDetection detection;
  detection.id = id;
  detection.corners_px = {cv::Point2d(0, 10) + offset, cv::Point2d(10, 10) + offset, cv::Point2d(10, 0) + offset,
                          cv::Point2d(0, 0) + offset};
  return detection;
}

TEST(CornerTagAverageTest, AveragesNoiseAwayAndRestartsWhenATagMoves) {
  CornerTagAverage average(4, 2.0);
  average.Add(Square(1, {100.0, 50.0}));
  TagDetection mean = average.Add(Square(1, {100.4, 50.0}));
  EXPECT_NEAR(mean.corners_px[0].x, 100.2, 1e-12);
  EXPECT_NEAR(mean.center_px.x, 105.2, 1e-12);
  average.Add(Square(1, {99.8, 50.0}));
  mean = average.Add(Square(1, {99.8, 50.0}));
  EXPECT_NEAR(mean.corners_px[2].x, 110.0, 1e-12);  // the mean of four frames
  mean = average.Add(Square(1, {101.0, 50.0}));     // beyond the window: exponential, weight 1/4
  EXPECT_NEAR(mean.corners_px[2].x, 110.25, 1e-12);
  // Another tag keeps its own average.
  EXPECT_NEAR(average.Add(Square(2, {0.0, 0.0})).corners_px[1].x, 10.0, 1e-12);
  // Moved by 5 px (the camera was knocked): the new place at once.
  mean = average.Add(Square(1, {106.0, 50.0}));
  EXPECT_NEAR(mean.corners_px[0].x, 106.0, 1e-12);
}

}  // namespace
}  // namespace sam::bridge
