#include "robot_bridge/vision/tracking_view.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

namespace sam::bridge {
namespace {

const cv::Scalar kDetection(0, 200, 255);
const cv::Scalar kGrid(255, 200, 0);
const cv::Scalar kReceptacle(0, 220, 0);
const cv::Scalar kRobot(255, 0, 255);
const cv::Scalar kCube(0, 0, 255);
const cv::Scalar kText(255, 255, 255);

cv::Point ToPixel(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

// Room points at `height_m` drawn as a polyline on the (distorted) camera image.
void DrawRoomPolyline(cv::Mat& image, const RoomFrame& frame, const LensUndistortion& lens,
                      const std::vector<sim::Vec2>& points, double height_m, const cv::Scalar& colour, int thickness,
                      bool closed) {
  std::vector<cv::Point2d> ideal;
  for (const sim::Vec2& p : points) ideal.push_back(frame.ImageFromRoom({p.x_m, p.y_m, height_m}));
  std::vector<cv::Point> pixels;
  for (const cv::Point2d& p : lens.DistortPoints(ideal)) pixels.push_back(ToPixel(p));
  cv::polylines(image, pixels, closed, colour, thickness, cv::LINE_AA);
}

// A straight room segment, sampled so that it bends with the lens as the real edge does.
std::vector<sim::Vec2> Segment(sim::Vec2 a, sim::Vec2 b, int pieces = 20) {
  std::vector<sim::Vec2> points;
  for (int i = 0; i <= pieces; ++i) {
    const double t = static_cast<double>(i) / pieces;
    points.push_back({a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m)});
  }
  return points;
}

std::vector<sim::Vec2> Box(const sim::Pose2& pose, double length_m, double width_m) {
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  std::vector<sim::Vec2> corners;
  for (const auto& [f, l] : {std::pair{0.5, 0.5}, std::pair{-0.5, 0.5}, std::pair{-0.5, -0.5}, std::pair{0.5, -0.5}}) {
    const double x = f * length_m, y = l * width_m;
    corners.push_back({pose.x_m + c * x - s * y, pose.y_m + s * x + c * y});
  }
  return corners;
}

}  // namespace

cv::Mat DrawTrackingView(const cv::Mat& camera_bgr, const TrackedScene& scene, const SceneTracker& tracker,
                         const TrackingViewStyle& style) {
  cv::Mat view = camera_bgr.clone();
  const LensUndistortion& lens = tracker.undistortion();
  const TagLayout& layout = tracker.layout();
  if (const auto& frame = tracker.room_frame()) {
    const double hx = style.room_length_m / 2, hy = style.room_width_m / 2;
    for (double x = -hx; x <= hx + 1e-9; x += style.grid_step_m) {
      DrawRoomPolyline(view, *frame, lens, Segment({x, -hy}, {x, hy}), 0.0, kGrid, 1, false);
    }
    for (double y = -hy; y <= hy + 1e-9; y += style.grid_step_m) {
      DrawRoomPolyline(view, *frame, lens, Segment({-hx, y}, {hx, y}), 0.0, kGrid, 1, false);
    }
    DrawRoomPolyline(view, *frame, lens, Segment({0, 0}, {style.grid_step_m, 0}, 4), 0.0, cv::Scalar(0, 0, 255), 3,
                     false);
    DrawRoomPolyline(view, *frame, lens, Segment({0, 0}, {0, style.grid_step_m}, 4), 0.0, cv::Scalar(0, 255, 0), 3,
                     false);
    if (const auto& receptacle = tracker.options().receptacle) {
      const sim::Vec2 c = receptacle->center_m;
      const double a = receptacle->half_length_m, b = receptacle->half_width_m;
      DrawRoomPolyline(view, *frame, lens,
                       {{c.x_m - a, c.y_m - b}, {c.x_m + a, c.y_m - b}, {c.x_m + a, c.y_m + b}, {c.x_m - a, c.y_m + b}},
                       0.0, kReceptacle, 2, true);
    }
    if (scene.robot) {
      DrawRoomPolyline(view, *frame, lens, Box(*scene.robot, style.robot_length_m, style.robot_width_m),
                       layout.robot.height_m, kRobot, 2, true);
      const sim::Vec2 nose{scene.robot->x_m + 0.08 * std::cos(scene.robot->heading_rad),
                           scene.robot->y_m + 0.08 * std::sin(scene.robot->heading_rad)};
      DrawRoomPolyline(view, *frame, lens, {scene.robot->position(), nose}, layout.robot.height_m, kRobot, 2, false);
    }
    for (const auto& [id, pose] : scene.cubes) {
      DrawRoomPolyline(view, *frame, lens, Box(pose, style.cube_side_m, style.cube_side_m), layout.cubes.height_m,
                       kCube, 2, true);
    }
  }
  for (const TagDetection& detection : scene.detections) {
    std::vector<cv::Point> outline;
    for (const cv::Point2d& p : detection.corners_px) outline.push_back(ToPixel(p));
    cv::polylines(view, outline, true, kDetection, 1, cv::LINE_AA);
    cv::circle(view, outline[0], 3, kDetection, cv::FILLED, cv::LINE_AA);
    cv::putText(view, std::to_string(detection.id), ToPixel(detection.center_px) + cv::Point(-8, 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, kDetection, 1, cv::LINE_AA);
  }
  char status[256];
  std::snprintf(status, sizeof(status), "t %.3f s  tags %zu  robot %s  cubes %zu  delivered %zu%s%s", scene.stamp_s,
                scene.detections.size(), scene.robot ? "seen" : "not seen", scene.cubes.size(),
                scene.delivered_cubes.size(),
                scene.room_frame_problem.empty() ? "" : "  room frame: ", scene.room_frame_problem.c_str());
  cv::rectangle(view, cv::Rect(0, 0, view.cols, 24), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(view, status, {6, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kText, 1, cv::LINE_AA);
  return view;
}

}  // namespace sam::bridge
