#include "learner/q_map_picture.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cassert>
#include <fstream>
#include <stdexcept>

namespace sam::learner {
namespace {

cv::Mat Channel(const sim::Observation& state, int channel) {
  cv::Mat plane(state.height, state.width, CV_32F);
  std::copy_n(state.data.data() + static_cast<std::size_t>(channel) * state.height * state.width,
              state.height * state.width, plane.ptr<float>());
  return plane;
}

cv::Mat ToByte(const cv::Mat& plane, double scale) {
  cv::Mat bytes;
  plane.convertTo(bytes, CV_8U, scale);
  return bytes;
}

}  // namespace

Picture StateAndQMapPicture(const sim::Observation& state, const std::vector<float>& q_values, int chosen_action,
                            int scale) {
  assert(q_values.size() == static_cast<std::size_t>(state.height) * state.width);
  // State as the authors draw it: R = robot, G = overhead map, B = last (distance) channel.
  const cv::Mat overhead = ToByte(Channel(state, 0), 255.0);
  cv::Mat robot = state.channels > 1 ? ToByte(Channel(state, 1), 255.0) : overhead;
  cv::Mat distance = state.channels > 2 ? Channel(state, state.channels - 1) : Channel(state, 0);
  double lo = 0, hi = 1;
  cv::minMaxLoc(distance, &lo, &hi);
  cv::Mat distance_bytes = ToByte((distance - lo) / std::max(hi - lo, 1e-9), 255.0);
  cv::Mat state_bgr;
  cv::merge(std::vector<cv::Mat>{distance_bytes, overhead, robot}, state_bgr);

  cv::Mat q(state.height, state.width, CV_32F, const_cast<float*>(q_values.data()));
  cv::minMaxLoc(q, &lo, &hi);
  cv::Mat q_bytes = ToByte((q - lo) / std::max(hi - lo, 1e-9), 255.0);
  cv::Mat q_jet;
  cv::applyColorMap(q_bytes, q_jet, cv::COLORMAP_JET);
  cv::Mat overhead_bgr;
  cv::cvtColor(overhead, overhead_bgr, cv::COLOR_GRAY2BGR);
  cv::Mat blended;
  cv::addWeighted(q_jet, 0.5, overhead_bgr, 0.5, 0.0, blended);

  cv::Mat side_by_side;
  cv::hconcat(state_bgr, blended, side_by_side);
  cv::resize(side_by_side, side_by_side, {}, scale, scale, cv::INTER_NEAREST);
  const int row = chosen_action / state.width, col = chosen_action % state.width;
  const cv::Point centre(col * scale + scale / 2, row * scale + scale / 2);
  for (int offset : {0, state.width * scale}) {
    cv::circle(side_by_side, centre + cv::Point(offset, 0), 3 * scale, cv::Scalar(255, 255, 255), 2);
  }
  Picture picture;
  picture.height = side_by_side.rows;
  picture.width = side_by_side.cols;
  picture.channels = 3;
  if (!cv::imencode(".png", side_by_side, picture.png)) throw std::runtime_error("PNG encoding failed");
  return picture;
}

void WritePicture(const Picture& picture, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(picture.png.data()), static_cast<std::streamsize>(picture.png.size()));
  if (!out) throw std::runtime_error("cannot write picture '" + path + "'");
}

}  // namespace sam::learner
