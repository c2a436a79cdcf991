#include "learner/episode_video.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace sam::learner {
namespace {

constexpr double kCubeSide_m = 0.044;
constexpr double kRobotRadius_m = 0.0640;
constexpr double kMargin_m = 0.05;

cv::Mat DrawScene(const sim::SceneSnapshot& scene, const std::vector<sim::Vec2>& trajectory, int ppm) {
  const double half_l = scene.room_length_m / 2 + kMargin_m, half_w = scene.room_width_m / 2 + kMargin_m;
  const int cols = static_cast<int>(std::ceil(2 * half_l * ppm)), rows = static_cast<int>(std::ceil(2 * half_w * ppm));
  auto px = [&](sim::Vec2 p) {
    return cv::Point(static_cast<int>(std::lround((p.x_m + half_l) * ppm)),
                     static_cast<int>(std::lround((half_w - p.y_m) * ppm)));
  };
  cv::Mat image(rows % 2 ? rows + 1 : rows, cols % 2 ? cols + 1 : cols, CV_8UC3, cv::Scalar(90, 90, 90));
  const double hl = scene.room_length_m / 2, hw = scene.room_width_m / 2;
  cv::rectangle(image, px({-hl, hw}), px({hl, -hw}), cv::Scalar(235, 235, 235), cv::FILLED);
  const double hr = scene.receptacle_width_m / 2;
  const sim::Vec2 c = scene.receptacle_center_m;
  cv::rectangle(image, px({c.x_m - hr, c.y_m + hr}), px({c.x_m + hr, c.y_m - hr}), cv::Scalar(120, 200, 120), cv::FILLED);
  for (const auto& obstacle : scene.obstacles) {
    std::vector<cv::Point> polygon;
    for (const auto& v : obstacle.polygon_m) polygon.push_back(px(v));
    if (!polygon.empty()) cv::fillConvexPoly(image, polygon, cv::Scalar(60, 60, 60));
  }
  for (const auto& cube : scene.cubes) {
    if (cube.removed) continue;
    std::vector<cv::Point> corners;
    for (int k = 0; k < 4; ++k) {
      const double a = cube.pose.heading_rad + M_PI / 4 + k * M_PI / 2;
      const double r = kCubeSide_m / std::sqrt(2.0);
      corners.push_back(px({cube.pose.x_m + r * std::cos(a), cube.pose.y_m + r * std::sin(a)}));
    }
    cv::fillConvexPoly(image, corners, cv::Scalar(40, 200, 240));
  }
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    cv::line(image, px(trajectory[i - 1]), px(trajectory[i]), cv::Scalar(220, 80, 40), 2, cv::LINE_AA);
  }
  const sim::Vec2 robot = scene.robot.position();
  cv::circle(image, px(robot), static_cast<int>(kRobotRadius_m * ppm), cv::Scalar(200, 60, 60), cv::FILLED, cv::LINE_AA);
  const sim::Vec2 nose{robot.x_m + kRobotRadius_m * std::cos(scene.robot.heading_rad),
                       robot.y_m + kRobotRadius_m * std::sin(scene.robot.heading_rad)};
  cv::line(image, px(robot), px(nose), cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
  return image;
}

}  // namespace

std::vector<unsigned char> SceneImagePng(const sim::SceneSnapshot& scene, const std::vector<sim::Vec2>& trajectory,
                                         int pixels_per_metre) {
  std::vector<unsigned char> png;
  cv::imencode(".png", DrawScene(scene, trajectory, pixels_per_metre), png);
  return png;
}

class EpisodeVideo::Impl {
 public:
  std::string stem;
  int ppm;
  double fps;
  std::vector<sim::Vec2> trajectory;
  cv::VideoWriter writer;
  bool tried_writer = false;
  std::string frames_dir;
  int frame_count = 0;
};

EpisodeVideo::EpisodeVideo(std::string path_stem, int pixels_per_metre, double frames_per_s) : impl_(std::make_unique<Impl>()) {
  impl_->stem = std::move(path_stem);
  impl_->ppm = pixels_per_metre;
  impl_->fps = frames_per_s;
}

EpisodeVideo::~EpisodeVideo() = default;

void EpisodeVideo::AddFrame(const sim::SceneSnapshot& scene) {
  impl_->trajectory.push_back(scene.robot.position());
  const cv::Mat image = DrawScene(scene, impl_->trajectory, impl_->ppm);
  if (!impl_->tried_writer) {
    impl_->tried_writer = true;
    impl_->writer.open(impl_->stem + ".mp4", cv::VideoWriter::fourcc('m', 'p', '4', 'v'), impl_->fps, image.size());
    if (!impl_->writer.isOpened()) {
      impl_->frames_dir = impl_->stem + "_frames";
      std::filesystem::create_directories(impl_->frames_dir);
    }
  }
  if (impl_->writer.isOpened()) {
    impl_->writer.write(image);
  } else {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", impl_->frame_count);
    cv::imwrite((std::filesystem::path(impl_->frames_dir) / name).string(), image);
  }
  ++impl_->frame_count;
}

std::string EpisodeVideo::Finish() {
  if (impl_->writer.isOpened()) {
    impl_->writer.release();
    return impl_->stem + ".mp4";
  }
  return impl_->frames_dir;
}

}  // namespace sam::learner
