#include "server/pictures/pictures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "server/files/atomic_file.h"
#include "server/sim/constants.h"

namespace sam::pictures {
namespace {

cv::Mat ChannelMat(const sim::Observation& observation, int channel) {
  cv::Mat mat(observation.height, observation.width, CV_32F);
  const float* source =
      observation.data.data() + static_cast<std::size_t>(channel) * observation.height * observation.width;
  std::copy(source, source + observation.height * observation.width, mat.ptr<float>());
  return mat;
}

cv::Mat Jet(const cv::Mat& values) {
  double low = 0, high = 0;
  cv::minMaxLoc(values, &low, &high);
  cv::Mat scaled;
  values.convertTo(scaled, CV_8U, high > low ? 255.0 / (high - low) : 0.0,
                   high > low ? -low * 255.0 / (high - low) : 0.0);
  cv::Mat colored;
  cv::applyColorMap(scaled, colored, cv::COLORMAP_JET);
  return colored;
}

void MarkAction(cv::Mat& image, std::optional<ActionPixel> action, int scale) {
  if (!action) return;
  const cv::Point center(action->col * scale + scale / 2, action->row * scale + scale / 2);
  cv::circle(image, center, 3 * scale, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  cv::circle(image, center, 3 * scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

}  // namespace

cv::Mat ChannelPicture(const sim::Observation& observation, int channel, std::optional<ActionPixel> action, int scale) {
  if (channel < 0 || channel >= observation.channels) {
    throw std::out_of_range("ChannelPicture: channel " + std::to_string(channel) + " of a state with " +
                            std::to_string(observation.channels) + " channels");
  }
  cv::Mat tile;
  cv::resize(Jet(ChannelMat(observation, channel)), tile,
             cv::Size(observation.width * scale, observation.height * scale), 0, 0, cv::INTER_NEAREST);
  MarkAction(tile, action, scale);
  return tile;
}

cv::Mat StatePicture(const sim::Observation& observation, const std::vector<std::string>& channel_names,
                     std::optional<ActionPixel> action, int scale) {
  const int title_px = 18, gap_px = 4;
  const int tile_w = observation.width * scale, tile_h = observation.height * scale;
  cv::Mat canvas(tile_h + title_px, observation.channels * (tile_w + gap_px) - gap_px, CV_8UC3, cv::Scalar(40, 40, 40));
  for (int c = 0; c < observation.channels; ++c) {
    ChannelPicture(observation, c, action, scale)
        .copyTo(canvas(cv::Rect(c * (tile_w + gap_px), title_px, tile_w, tile_h)));
    const std::string name =
        c < static_cast<int>(channel_names.size()) ? channel_names[c] : "channel " + std::to_string(c);
    cv::putText(canvas, name, cv::Point(c * (tile_w + gap_px) + 2, title_px - 5), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(230, 230, 230), 1, cv::LINE_AA);
  }
  return canvas;
}

cv::Mat QValuePicture(const sim::Observation& observation, const std::vector<float>& q_values,
                      std::optional<ActionPixel> action, int scale) {
  if (q_values.size() != static_cast<std::size_t>(observation.height) * observation.width) {
    throw std::invalid_argument("QValuePicture: " + std::to_string(q_values.size()) + " Q values for a " +
                                std::to_string(observation.height) + "x" + std::to_string(observation.width) +
                                " state");
  }
  cv::Mat overhead = ChannelMat(observation, 0);
  cv::Mat grey8, grey;
  overhead.convertTo(grey8, CV_8U, 255.0);
  cv::cvtColor(grey8, grey, cv::COLOR_GRAY2BGR);
  cv::Mat q(observation.height, observation.width, CV_32F, const_cast<float*>(q_values.data()));
  cv::Mat blended;
  cv::addWeighted(Jet(q), 0.6, grey, 0.4, 0.0, blended);
  cv::Mat picture;
  cv::resize(blended, picture, cv::Size(observation.width * scale, observation.height * scale), 0, 0,
             cv::INTER_NEAREST);
  MarkAction(picture, action, scale);
  return picture;
}

cv::Mat StateBesideQValuePicture(const sim::Observation& observation, const std::vector<float>& q_values,
                                 std::optional<ActionPixel> action, int scale) {
  auto bytes = [](const cv::Mat& plane) {
    double low = 0, high = 0;
    cv::minMaxLoc(plane, &low, &high);
    cv::Mat result;
    plane.convertTo(result, CV_8U, 255.0 / std::max(high - low, 1e-9), -low * 255.0 / std::max(high - low, 1e-9));
    return result;
  };
  cv::Mat overhead;
  ChannelMat(observation, 0).convertTo(overhead, CV_8U, 255.0);
  cv::Mat robot = observation.channels > 1 ? bytes(ChannelMat(observation, 1)) : overhead;
  cv::Mat distance = bytes(ChannelMat(observation, observation.channels - 1));
  cv::Mat state;
  cv::merge(std::vector<cv::Mat>{distance, overhead, robot}, state);
  cv::resize(state, state, cv::Size(observation.width * scale, observation.height * scale), 0, 0, cv::INTER_NEAREST);
  MarkAction(state, action, scale);
  cv::Mat picture;
  cv::hconcat(state, QValuePicture(observation, q_values, action, scale), picture);
  return picture;
}

std::vector<unsigned char> EncodePng(const cv::Mat& image) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) {
    throw std::runtime_error("EncodePng: could not encode a " + std::to_string(image.cols) + "x" +
                             std::to_string(image.rows) + " image");
  }
  return png;
}

cv::Mat ScenePicture(const sim::SceneSnapshot& scene, const std::vector<sim::Vec2>& path, double pixels_per_meter) {
  const double margin_m = 0.05;
  auto even = [](double size) { return 2 * static_cast<int>(std::ceil(size / 2)); };
  const int width = even((scene.room_length_m + 2 * margin_m) * pixels_per_meter);
  const int height = even((scene.room_width_m + 2 * margin_m) * pixels_per_meter);
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(200, 200, 200));
  auto to_px = [&](sim::Vec2 p) {
    return cv::Point(static_cast<int>(std::lround((p.x_m + scene.room_length_m / 2 + margin_m) * pixels_per_meter)),
                     static_cast<int>(std::lround((scene.room_width_m / 2 + margin_m - p.y_m) * pixels_per_meter)));
  };
  auto fill_polygon = [&](const std::vector<sim::Vec2>& polygon, const cv::Scalar& color) {
    std::vector<cv::Point> points;
    for (const auto& v : polygon) points.push_back(to_px(v));
    cv::fillConvexPoly(image, points, color, cv::LINE_AA);
  };
  const double hl = scene.room_length_m / 2, hw = scene.room_width_m / 2;
  fill_polygon({{-hl, -hw}, {hl, -hw}, {hl, hw}, {-hl, hw}}, cv::Scalar(250, 250, 250));
  const double hr = scene.receptacle_width_m / 2;
  const sim::Vec2 r = scene.receptacle_center_m;
  fill_polygon({{r.x_m - hr, r.y_m - hr}, {r.x_m + hr, r.y_m - hr}, {r.x_m + hr, r.y_m + hr}, {r.x_m - hr, r.y_m + hr}},
               cv::Scalar(89, 87, 255));
  for (const auto& obstacle : scene.obstacles) fill_polygon(obstacle.polygon_m, cv::Scalar(120, 120, 120));
  const double cube_half = sim::kCubeWidth_m / 2;
  for (const auto& cube : scene.cubes) {
    if (cube.removed) continue;
    std::vector<sim::Vec2> square;
    for (auto [dx, dy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const double c = std::cos(cube.pose.heading_rad), s = std::sin(cube.pose.heading_rad);
      square.push_back({cube.pose.x_m + cube_half * (c * dx - s * dy), cube.pose.y_m + cube_half * (s * dx + c * dy)});
    }
    fill_polygon(square, cv::Scalar(72, 201, 237));
  }
  for (std::size_t k = 1; k < path.size(); ++k) {
    cv::line(image, to_px(path[k - 1]), to_px(path[k]), cv::Scalar(167, 121, 78), 2, cv::LINE_AA);
  }
  // Robot: the base box ahead of the origin, the cylinder behind, and a heading tick.
  const sim::Pose2& robot = scene.robot;
  const double c = std::cos(robot.heading_rad), s = std::sin(robot.heading_rad);
  auto robot_point = [&](double forward, double left) {
    return sim::Vec2{robot.x_m + forward * c - left * s, robot.y_m + forward * s + left * c};
  };
  const cv::Scalar body(70, 70, 70);
  cv::circle(image, to_px(robot_point(sim::kRobotCylinderOffset_m, 0)),
             static_cast<int>(sim::kRobotCylinderRadius_m * pixels_per_meter), body, -1, cv::LINE_AA);
  const double box_back_m = sim::kRobotBoxOffset_m - sim::kRobotBoxLength_m / 2;
  const double box_front_m = sim::kRobotBoxOffset_m + sim::kRobotBoxLength_m / 2;
  const double box_half_width_m = sim::kRobotBoxWidth_m / 2;
  fill_polygon({robot_point(box_back_m, -box_half_width_m), robot_point(box_front_m, -box_half_width_m),
                robot_point(box_front_m, box_half_width_m), robot_point(box_back_m, box_half_width_m)},
               body);
  cv::line(image, to_px(robot_point(sim::kRobotFrontEdge_m, -sim::kRobotHalfWidth_m)),
           to_px(robot_point(sim::kRobotFrontEdge_m, sim::kRobotHalfWidth_m)), cv::Scalar(40, 40, 220), 3,
           cv::LINE_AA);  // the blade
  return image;
}

void WriteImage(const std::string& path, const cv::Mat& image) {
  const std::string extension = std::filesystem::path(path).extension().string();
  std::vector<unsigned char> encoded;
  if (extension.empty() || !cv::imencode(extension, image, encoded)) {
    throw std::runtime_error("WriteImage: could not encode a " + std::to_string(image.cols) + "x" +
                             std::to_string(image.rows) + " image as '" + extension + "' for '" + path +
                             "' (the extension names the format: .png, .jpg, ...)");
  }
  files::WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

}  // namespace sam::pictures
