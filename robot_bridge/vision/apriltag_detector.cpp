#include "robot_bridge/vision/apriltag_detector.h"

#include <apriltag/apriltag.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "robot_bridge/config/config_error.h"
#include "server/sim/text_values.h"

namespace sam::bridge {
namespace {

// The library places pixel centres at +0.5 (a pixel spans [i, i + 1]); OpenCV, the camera matrix
// and everything else here place them at integers.
constexpr double kLibraryPixelOffset_px = 0.5;

DetectorOptions Checked(const DetectorOptions& options) {
  if (!(options.decimate >= 1.0) || !std::isfinite(options.decimate)) {
    throw ConfigError("detector decimate must be a number >= 1, got " + sim::FormatDoubleText(options.decimate));
  }
  if (!(options.blur_sigma_px >= 0.0) || !std::isfinite(options.blur_sigma_px)) {
    throw ConfigError("detector blur_sigma_px must be >= 0, got " + sim::FormatDoubleText(options.blur_sigma_px));
  }
  if (options.threads < 1 || options.threads > 64) {
    throw ConfigError("detector threads must be in [1, 64], got " + std::to_string(options.threads));
  }
  if (options.max_hamming_bits < 0 || options.max_hamming_bits > 3) {
    throw ConfigError("detector max_hamming_bits must be in [0, 3], got " + std::to_string(options.max_hamming_bits));
  }
  return options;
}

}  // namespace

AprilTagDetector::AprilTagDetector(const DetectorOptions& options)
    : options_(Checked(options)), family_(options.family) {
  detector_ = apriltag_detector_create();
  apriltag_detector_add_family_bits(detector_, family_.get(), options_.max_hamming_bits);
  detector_->quad_decimate = static_cast<float>(options_.decimate);
  detector_->quad_sigma = static_cast<float>(options_.blur_sigma_px);
  detector_->nthreads = options_.threads;
  detector_->refine_edges = options_.refine_edges;
}

AprilTagDetector::~AprilTagDetector() { apriltag_detector_destroy(detector_); }

std::vector<TagDetection> AprilTagDetector::Detect(const cv::Mat& image) {
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image.isContinuous() ? image : image.clone();
  }
  image_u8_t view{gray.cols, gray.rows, static_cast<int32_t>(gray.step[0]), gray.data};
  zarray_t* found = apriltag_detector_detect(detector_, &view);
  std::vector<TagDetection> detections;
  detections.reserve(zarray_size(found));
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* raw = nullptr;
    zarray_get(found, i, &raw);
    TagDetection detection;
    detection.id = raw->id;
    for (int k = 0; k < 4; ++k) {
      detection.corners_px[k] = {raw->p[k][0] - kLibraryPixelOffset_px, raw->p[k][1] - kLibraryPixelOffset_px};
    }
    detection.center_px = {raw->c[0] - kLibraryPixelOffset_px, raw->c[1] - kLibraryPixelOffset_px};
    detection.hamming = raw->hamming;
    detection.decision_margin = raw->decision_margin;
    detections.push_back(detection);
  }
  apriltag_detections_destroy(found);
  std::sort(detections.begin(), detections.end(), [](const TagDetection& a, const TagDetection& b) {
    return a.id != b.id ? a.id < b.id : a.center_px.x < b.center_px.x;
  });
  return detections;
}

}  // namespace sam::bridge
