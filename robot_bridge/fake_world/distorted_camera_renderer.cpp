#include "robot_bridge/fake_world/distorted_camera_renderer.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace sam::bridge {
namespace {

constexpr int kMapGridStep_px = 8;  // the undistortion is smooth: solve it on a grid, interpolate between
constexpr int kDrawShiftBits = 4;
constexpr int kNoiseSlack_px = 97;  // odd, so that consecutive windows rarely line up

}  // namespace

DistortedCameraRenderer::DistortedCameraRenderer(const CameraIntrinsics& intrinsics, int supersample)
    : intrinsics_(intrinsics), supersample_(supersample) {
  assert(supersample >= 1 && supersample <= 4);
  const int width = intrinsics.image_size.width, height = intrinsics.image_size.height;
  const int grid_cols = (width - 1) / kMapGridStep_px + 2, grid_rows = (height - 1) / kMapGridStep_px + 2;
  std::vector<cv::Point2d> grid;
  grid.reserve(static_cast<std::size_t>(grid_cols) * grid_rows);
  for (int r = 0; r < grid_rows; ++r) {
    for (int c = 0; c < grid_cols; ++c) grid.emplace_back(c * kMapGridStep_px, r * kMapGridStep_px);
  }
  std::vector<cv::Point2d> ideal;
  const cv::Mat matrix(intrinsics.camera_matrix);
  cv::undistortPoints(grid, ideal, matrix, intrinsics.distortion_coefficients, cv::noArray(), matrix,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-10));

  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  for (const cv::Point2d& p : ideal) {
    min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  }
  min_x = std::max(min_x, -0.5 * width), max_x = std::min(max_x, 1.5 * width);
  min_y = std::max(min_y, -0.5 * height), max_y = std::min(max_y, 1.5 * height);
  canvas_origin_px_ = {std::floor(min_x) - 2, std::floor(min_y) - 2};
  const cv::Size canvas_1x(static_cast<int>(std::ceil(max_x) - canvas_origin_px_.x) + 3,
                           static_cast<int>(std::ceil(max_y) - canvas_origin_px_.y) + 3);
  canvas_size_ = canvas_1x * supersample_;
  const double s = supersample_;
  const cv::Matx33d to_canvas(s, 0, (0.5 - canvas_origin_px_.x) * s - 0.5, 0, s, (0.5 - canvas_origin_px_.y) * s - 0.5,
                              0, 0, 1);
  canvas_matrix_ = to_canvas * intrinsics.camera_matrix;

  cv::Mat map_x(height, width, CV_32F), map_y(height, width, CV_32F);
  for (int y = 0; y < height; ++y) {
    const int r = y / kMapGridStep_px;
    const double fy = static_cast<double>(y - r * kMapGridStep_px) / kMapGridStep_px;
    for (int x = 0; x < width; ++x) {
      const int c = x / kMapGridStep_px;
      const double fx = static_cast<double>(x - c * kMapGridStep_px) / kMapGridStep_px;
      const cv::Point2d& p00 = ideal[r * grid_cols + c];
      const cv::Point2d& p01 = ideal[r * grid_cols + c + 1];
      const cv::Point2d& p10 = ideal[(r + 1) * grid_cols + c];
      const cv::Point2d& p11 = ideal[(r + 1) * grid_cols + c + 1];
      const cv::Point2d p = (p00 * (1 - fx) + p01 * fx) * (1 - fy) + (p10 * (1 - fx) + p11 * fx) * fy;
      map_x.at<float>(y, x) = static_cast<float>(p.x - canvas_origin_px_.x);
      map_y.at<float>(y, x) = static_cast<float>(p.y - canvas_origin_px_.y);
    }
  }
  cv::convertMaps(map_x, map_y, distort_map1_, distort_map2_, CV_16SC2);
}

void DistortedCameraRenderer::Begin(const CameraPose& pose, const cv::Scalar& background_bgr) {
  pose_ = pose;
  canvas_.create(canvas_size_, CV_8UC3);
  canvas_.setTo(background_bgr);
}

cv::Point2d DistortedCameraRenderer::ProjectToCanvas(const cv::Vec3d& camera_point) const {
  const cv::Vec3d p = canvas_matrix_ * camera_point;
  return {p[0] / p[2], p[1] / p[2]};
}

void DistortedCameraRenderer::FillConvexPolygon(const std::vector<cv::Point3d>& corners_m, const cv::Scalar& bgr) {
  std::vector<cv::Point> points;
  points.reserve(corners_m.size());
  for (const cv::Point3d& corner : corners_m) {
    const cv::Vec3d camera_point = pose_.ToCamera(corner);
    if (camera_point[2] < 1e-6) return;
    const cv::Point2d p = ProjectToCanvas(camera_point) * (1 << kDrawShiftBits);
    points.emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  }
  cv::fillConvexPoly(canvas_, points, bgr, cv::LINE_AA, kDrawShiftBits);
}

void DistortedCameraRenderer::DrawTexture(const cv::Mat& texture, const cv::Point3d& origin_m,
                                          const cv::Vec3d& column_step_m, const cv::Vec3d& row_step_m) {
  const cv::Vec3d origin(origin_m.x, origin_m.y, origin_m.z);
  const cv::Vec3d cols = column_step_m * texture.cols, rows = row_step_m * texture.rows;
  const cv::Vec3d corners[4] = {origin, origin + cols, origin + cols + rows, origin + rows};
  cv::Point2d projected[4];
  for (int k = 0; k < 4; ++k) {
    const cv::Vec3d camera_point = pose_.ToCamera({corners[k][0], corners[k][1], corners[k][2]});
    if (camera_point[2] < 1e-6) return;
    projected[k] = ProjectToCanvas(camera_point);
  }
  double min_x = projected[0].x, max_x = min_x, min_y = projected[0].y, max_y = min_y;
  for (const cv::Point2d& p : projected) {
    min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  }
  const cv::Rect box(cv::Point(static_cast<int>(std::floor(min_x)) - 1, static_cast<int>(std::floor(min_y)) - 1),
                     cv::Point(static_cast<int>(std::ceil(max_x)) + 2, static_cast<int>(std::ceil(max_y)) + 2));
  const cv::Rect roi = box & cv::Rect(cv::Point(0, 0), canvas_size_);
  if (roi.empty()) return;

  const double column_px = std::max(cv::norm(projected[1] - projected[0]), cv::norm(projected[2] - projected[3]));
  const double row_px = std::max(cv::norm(projected[3] - projected[0]), cv::norm(projected[2] - projected[1]));
  const double texel_px = std::max(column_px / texture.cols, row_px / texture.rows);
  const int enlarge = std::clamp(static_cast<int>(std::ceil(texel_px)), 1, 64);
  cv::Mat colour;
  if (texture.channels() == 1) {
    cv::cvtColor(texture, colour, cv::COLOR_GRAY2BGR);
  } else {
    colour = texture;
  }
  cv::Mat enlarged;
  cv::resize(colour, enlarged, cv::Size(), enlarge, enlarge, cv::INTER_NEAREST);

  // Enlarged texel (a, b) has its centre at origin + (a + 0.5) / k * column_step + (b + 0.5) / k * row_step.
  const cv::Vec3d a_step = pose_.rotation * (column_step_m / enlarge);
  const cv::Vec3d b_step = pose_.rotation * (row_step_m / enlarge);
  const cv::Vec3d base =
      pose_.rotation * (origin + (column_step_m + row_step_m) * (0.5 / enlarge)) + pose_.translation_m;
  const cv::Matx33d plane(a_step[0], b_step[0], base[0], a_step[1], b_step[1], base[1], a_step[2], b_step[2], base[2]);
  const cv::Matx33d shift(1, 0, -roi.x, 0, 1, -roi.y, 0, 0, 1);
  const cv::Matx33d homography = shift * canvas_matrix_ * plane;
  cv::Mat target = canvas_(roi);
  cv::warpPerspective(enlarged, target, cv::Mat(homography), roi.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
}

cv::Mat DistortedCameraRenderer::Finish(double blur_sigma_px, double noise_std, cv::RNG& rng) {
  cv::Mat small;
  if (supersample_ > 1) {
    cv::resize(canvas_, small, canvas_size_ / supersample_, 0, 0, cv::INTER_AREA);
  } else {
    small = canvas_;
  }
  cv::Mat image;
  cv::remap(small, image, distort_map1_, distort_map2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  if (blur_sigma_px > 0) cv::GaussianBlur(image, image, cv::Size(), blur_sigma_px);
  if (noise_std > 0) {
    if (noise_field_.empty() || noise_field_std_ != noise_std) {
      noise_field_.create(image.rows + kNoiseSlack_px, image.cols + kNoiseSlack_px, CV_16SC3);
      rng.fill(noise_field_, cv::RNG::NORMAL, 0.0, noise_std);
      noise_field_std_ = noise_std;
    }
    const cv::Rect window(rng.uniform(0, kNoiseSlack_px), rng.uniform(0, kNoiseSlack_px), image.cols, image.rows);
    cv::Mat noisy;
    cv::add(image, noise_field_(window), noisy, cv::noArray(), CV_8U);
    image = noisy;
  }
  return image;
}

cv::Point2d DistortedCameraRenderer::ProjectToImage(const cv::Point3d& room_m) const {
  cv::Vec3d rvec;
  cv::Rodrigues(pose_.rotation, rvec);
  std::vector<cv::Point2d> image;
  cv::projectPoints(std::vector<cv::Point3d>{room_m}, rvec, pose_.translation_m, cv::Mat(intrinsics_.camera_matrix),
                    intrinsics_.distortion_coefficients, image);
  return image[0];
}

}  // namespace sam::bridge
