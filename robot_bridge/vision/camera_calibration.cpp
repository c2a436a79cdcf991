#include "robot_bridge/vision/camera_calibration.h"

#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <map>

#include "robot_bridge/config/config_error.h"
#include "server/sim/text_values.h"

namespace sam::bridge {
namespace {

constexpr int kMinCharucoCorners = 6;

const std::map<std::string, cv::aruco::PREDEFINED_DICTIONARY_NAME>& Dictionaries() {
  static const std::map<std::string, cv::aruco::PREDEFINED_DICTIONARY_NAME> names = {
      {"DICT_4X4_50", cv::aruco::DICT_4X4_50},   {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
      {"DICT_4X4_250", cv::aruco::DICT_4X4_250}, {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
      {"DICT_5X5_100", cv::aruco::DICT_5X5_100}, {"DICT_5X5_250", cv::aruco::DICT_5X5_250},
      {"DICT_6X6_50", cv::aruco::DICT_6X6_50},   {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
      {"DICT_7X7_50", cv::aruco::DICT_7X7_50},   {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
  };
  return names;
}

void CheckBoard(const CalibrationBoard& board) {
  if (board.squares_x < 3 || board.squares_y < 3 || board.squares_x > 100 || board.squares_y > 100) {
    throw ConfigError("calibration board must have 3 to 100 squares each way, got " + std::to_string(board.squares_x) +
                      " x " + std::to_string(board.squares_y));
  }
  if (!(board.square_m > 0)) {
    throw ConfigError("calibration board square size must be > 0 m, got " + sim::FormatDoubleText(board.square_m));
  }
  if (board.kind == CalibrationBoardKind::kCharuco) {
    if (!(board.marker_m > 0) || board.marker_m >= board.square_m) {
      throw ConfigError("ChArUco marker size must be > 0 and smaller than the square (" +
                        sim::FormatDoubleText(board.square_m) + " m), got " + sim::FormatDoubleText(board.marker_m));
    }
    if (!Dictionaries().count(board.dictionary)) {
      throw ConfigError("unknown ArUco dictionary '" + sim::ExcerptForMessage(board.dictionary) + "'" +
                        sim::DidYouMean(board.dictionary, CharucoDictionaryNames()) +
                        "; allowed: " + sim::JoinNames(CharucoDictionaryNames()));
    }
  }
}

cv::Ptr<cv::aruco::CharucoBoard> MakeCharuco(const CalibrationBoard& board) {
  return cv::aruco::CharucoBoard::create(board.squares_x, board.squares_y, static_cast<float>(board.square_m),
                                         static_cast<float>(board.marker_m),
                                         cv::aruco::getPredefinedDictionary(Dictionaries().at(board.dictionary)));
}

cv::Mat Gray(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  return gray;
}

}  // namespace

const std::vector<std::string>& CharucoDictionaryNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const auto& [name, value] : Dictionaries()) list.push_back(name);
    return list;
  }();
  return names;
}

cv::Mat CalibrationBoard::Draw(int pixels_per_square) const {
  CheckBoard(*this);
  const cv::Size inner(squares_x * pixels_per_square, squares_y * pixels_per_square);
  cv::Mat page(inner.height + 2 * pixels_per_square, inner.width + 2 * pixels_per_square, CV_8UC1, cv::Scalar(255));
  cv::Mat board_area = page(cv::Rect(pixels_per_square, pixels_per_square, inner.width, inner.height));
  if (kind == CalibrationBoardKind::kCharuco) {
    cv::Mat drawn;
    MakeCharuco(*this)->draw(inner, drawn, 0, 1);
    drawn.copyTo(board_area);
  } else {
    for (int row = 0; row < squares_y; ++row) {
      for (int col = 0; col < squares_x; ++col) {
        if ((row + col) % 2 == 0) {
          board_area(cv::Rect(col * pixels_per_square, row * pixels_per_square, pixels_per_square, pixels_per_square))
              .setTo(0);
        }
      }
    }
  }
  return page;
}

CalibrationResult CalibrateCamera(const std::vector<CalibrationImage>& images, const CalibrationBoard& board,
                                  int min_views) {
  CheckBoard(board);
  CalibrationResult result;
  cv::Size image_size;
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<cv::Mat> charuco_corners, charuco_ids;
  const cv::Ptr<cv::aruco::CharucoBoard> charuco =
      board.kind == CalibrationBoardKind::kCharuco ? MakeCharuco(board) : nullptr;
  const cv::Size inner_corners(board.squares_x - 1, board.squares_y - 1);
  std::vector<cv::Point3f> chessboard_points;
  for (int row = 0; row < inner_corners.height; ++row) {
    for (int col = 0; col < inner_corners.width; ++col) {
      chessboard_points.emplace_back(static_cast<float>((col + 1) * board.square_m),
                                     static_cast<float>((row + 1) * board.square_m), 0.0f);
    }
  }

  for (const CalibrationImage& view : images) {
    if (image_size.empty()) image_size = view.image.size();
    if (view.image.size() != image_size) {
      throw ConfigError("calibration image '" + view.name + "' is " + std::to_string(view.image.cols) + "x" +
                        std::to_string(view.image.rows) + " but the first was " + std::to_string(image_size.width) +
                        "x" + std::to_string(image_size.height));
    }
    const cv::Mat gray = Gray(view.image);
    if (charuco) {
      std::vector<std::vector<cv::Point2f>> marker_corners;
      std::vector<int> marker_ids;
      cv::aruco::detectMarkers(gray, charuco->dictionary, marker_corners, marker_ids);
      cv::Mat corners, ids;
      if (!marker_ids.empty())
        cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, gray, charuco, corners, ids);
      if (ids.total() < static_cast<std::size_t>(kMinCharucoCorners)) {
        result.rejected.push_back(view.name);
        continue;
      }
      charuco_corners.push_back(corners);
      charuco_ids.push_back(ids);
    } else {
      std::vector<cv::Point2f> corners;
      const bool found = cv::findChessboardCorners(gray, inner_corners, corners,
                                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
      if (!found) {
        result.rejected.push_back(view.name);
        continue;
      }
      cv::cornerSubPix(gray, corners, cv::Size(5, 5), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 50, 1e-3));
      image_points.push_back(corners);
      object_points.push_back(chessboard_points);
    }
    result.used.push_back(view.name);
  }
  if (static_cast<int>(result.used.size()) < min_views) {
    throw ConfigError("calibration found the board in " + std::to_string(result.used.size()) + " of " +
                      std::to_string(images.size()) + " images, at least " + std::to_string(min_views) + " needed" +
                      (result.rejected.empty() ? "" : "; not found in: " + sim::JoinNames(result.rejected)));
  }
  cv::Mat matrix, distortion;
  if (charuco) {
    result.rms_reprojection_error_px =
        cv::aruco::calibrateCameraCharuco(charuco_corners, charuco_ids, charuco, image_size, matrix, distortion);
  } else {
    std::vector<cv::Mat> rvecs, tvecs;
    result.rms_reprojection_error_px =
        cv::calibrateCamera(object_points, image_points, image_size, matrix, distortion, rvecs, tvecs);
  }
  result.intrinsics.camera_matrix = cv::Matx33d(matrix);
  distortion.reshape(1, 1).convertTo(result.intrinsics.distortion_coefficients, CV_64F);
  result.intrinsics.image_size = image_size;
  return result;
}

}  // namespace sam::bridge
