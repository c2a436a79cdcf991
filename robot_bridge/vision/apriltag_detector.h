// AprilTag detection with the apriltag library.
//
// Corner order (the library's): looking at the printed tag upright, corners_px[0] is its
// bottom-left corner, then bottom-right, top-right, top-left (counter-clockwise on the paper).
// The corners are the outer corners of the tag's black square, in pixels of the image given
// (x right, y down, pixel centres at integers as in OpenCV: the library's own coordinates, whose
// pixel centres sit at +0.5, are shifted by half a pixel to match).
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "robot_bridge/vision/tag_family.h"

struct apriltag_detector;

namespace sam::bridge {

struct TagDetection {
  int id = 0;
  std::array<cv::Point2d, 4> corners_px;
  cv::Point2d center_px;
  int hamming = 0;               // bits corrected
  double decision_margin = 0.0;  // the library's confidence: larger is better
};

struct DetectorOptions {
  std::string family = "tag36h11";
  double decimate = 2.0;  // quad_decimate: >= 1; larger is faster and less precise (corners are refined at full size)
  double blur_sigma_px = 0.0;  // quad_sigma: Gaussian blur before finding quads, >= 0
  int threads = 1;             // 1..64
  bool refine_edges = true;
  int max_hamming_bits = 2;  // bits the library may correct: 0..3
};

class AprilTagDetector {
 public:
  // Throws ConfigError naming the option and what is allowed.
  explicit AprilTagDetector(const DetectorOptions& options);
  ~AprilTagDetector();
  AprilTagDetector(const AprilTagDetector&) = delete;
  AprilTagDetector& operator=(const AprilTagDetector&) = delete;

  const DetectorOptions& options() const { return options_; }
  const TagFamily& family() const { return family_; }

  // `image` is CV_8UC1 or CV_8UC3 (BGR). Detections are sorted by id, then by centre x. Not
  // thread-safe: one detector per thread.
  std::vector<TagDetection> Detect(const cv::Mat& image);

 private:
  DetectorOptions options_;
  TagFamily family_;
  apriltag_detector* detector_ = nullptr;
};

}  // namespace sam::bridge
