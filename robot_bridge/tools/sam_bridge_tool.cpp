// sam_bridge_tool: the robot bridge's camera and tag tools.
//   tags       tag sheets of a tag layout at exact physical size (PNG and PDF)
//   calibrate  camera intrinsics from chessboard or ChArUco photographs (OpenCV FileStorage YAML)
//   detect     the AprilTags in one image, as one JSON object
//   track      a station's live tracking view (detections, room frame, robot, cubes) as images
// Exit codes: 0 done, 2 bad flags or input (the message says which), 1 anything else.
#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "robot_bridge/tools/detections_json.h"
#include "robot_bridge/tools/print_files.h"
#include "robot_bridge/tools/station_vision.h"
#include "robot_bridge/tools/tag_sheet.h"
#include "robot_bridge/vision/apriltag_detector.h"
#include "robot_bridge/vision/camera_calibration.h"
#include "robot_bridge/vision/camera_source.h"
#include "robot_bridge/vision/scene_tracker.h"
#include "robot_bridge/vision/tracking_view.h"
#include "robot_bridge/vision/vision_errors.h"
#include "server/cli/exit_codes.h"
#include "server/cli/number_checks.h"
#include "server/files/atomic_file.h"
#include "server/pictures/pictures.h"

namespace {

namespace fs = std::filesystem;
using namespace sam::bridge;

// Bad input the user can fix: exit code 2.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

void RunTags(const std::string& layout_path, const std::string& out_dir, double dpi, const std::string& format,
             const std::string& page) {
  const TagLayout layout = LoadTagLayout(layout_path);
  SheetSpec spec;
  spec.dots_per_inch = dpi;
  if (page == "letter") spec.page_width_m = 0.2159, spec.page_height_m = 0.2794;
  const TagFamily family(layout.family);
  const std::vector<cv::Mat> pages = RenderTagSheets(TagSheetItems(layout), family, spec);
  fs::create_directories(out_dir);
  if (format == "png" || format == "both") {
    for (std::size_t i = 0; i < pages.size(); ++i) {
      const fs::path path = fs::path(out_dir) / ("tags_page" + std::to_string(i + 1) + ".png");
      sam::files::WriteFileAtomically(path, PngWithResolution(pages[i], dpi));
      std::printf("wrote %s\n", path.c_str());
    }
  }
  if (format == "pdf" || format == "both") {
    const fs::path path = fs::path(out_dir) / "tags.pdf";
    sam::files::WriteFileAtomically(path, ImagePagesPdf(pages, dpi));
    std::printf("wrote %s\n", path.c_str());
  }
  std::printf(
      "%zu page(s) of %s tags at %g dpi: print at 100%% scale (no fitting to the page), then check the "
      "100 mm bar\n",
      pages.size(), layout.family.c_str(), dpi);
}

void RunCalibrate(const std::string& images_dir, const CalibrationBoard& board, const std::string& out_path) {
  std::vector<fs::path> files;
  std::error_code error;
  if (!fs::is_directory(images_dir, error)) throw InputError("--images '" + images_dir + "' is not a folder");
  for (const auto& entry : fs::directory_iterator(images_dir)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<CalibrationImage> images;
  for (const fs::path& file : files) {
    cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (!image.empty()) images.push_back({file.filename().string(), image});
  }
  if (images.empty()) throw InputError("--images '" + images_dir + "' holds no readable images");
  const CalibrationResult result = CalibrateCamera(images, board);
  SaveCameraIntrinsics(out_path, result.intrinsics, result.rms_reprojection_error_px);
  const cv::Matx33d& k = result.intrinsics.camera_matrix;
  std::printf("board found in %zu of %zu images; RMS reprojection error %.3f px\n", result.used.size(), images.size(),
              result.rms_reprojection_error_px);
  for (const std::string& name : result.rejected) std::printf("  not found in %s\n", name.c_str());
  std::printf("fx %.2f fy %.2f cx %.2f cy %.2f; wrote %s\n", k(0, 0), k(1, 1), k(0, 2), k(1, 2), out_path.c_str());
}

void RunDetect(const std::string& image_path, const std::string& family, double decimate) {
  std::error_code error;
  if (!fs::is_regular_file(image_path, error)) throw InputError("--image '" + image_path + "' is not a file");
  const cv::Mat image = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw InputError("cannot read image '" + image_path + "'");
  DetectorOptions options;
  options.family = family;
  options.decimate = decimate;
  AprilTagDetector detector(options);
  std::cout << DetectionsJson(detector.Detect(image)).dump() << std::endl;
}

void RunTrack(const std::string& config_path, const std::string& station_name, const std::string& out_dir, int frames) {
  const StationVision station = LoadStationVision(config_path, station_name);
  const CameraIntrinsics intrinsics = LoadCameraIntrinsics(station.camera.calibration_path);
  SceneTracker tracker(station.layout, intrinsics, station.tracking);
  const auto start = std::chrono::steady_clock::now();
  auto source = OpenCameraSource(station.camera, [start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  });
  TrackingViewStyle style;
  style.room_length_m = station.room_length_m;
  style.room_width_m = station.room_width_m;
  fs::create_directories(out_dir);
  std::printf("station %s: %s, room %s\n", station.name.c_str(), source->Describe().c_str(),
              station.room_preset.c_str());
  int written = 0;
  for (; frames <= 0 || written < frames; ++written) {
    const std::optional<CameraFrame> frame = source->Read();
    if (!frame) break;
    const TrackedScene scene = tracker.Update(frame->bgr, frame->stamp_s);
    char name[64];
    std::snprintf(name, sizeof(name), "track_%06d.png", written);
    sam::pictures::WriteImage((fs::path(out_dir) / name).string(), DrawTrackingView(frame->bgr, scene, tracker, style));
    std::printf("frame %d t %.3f s: %zu tags, robot ", written, scene.stamp_s, scene.detections.size());
    if (scene.robot) {
      std::printf("(%.4f, %.4f) m %.1f deg", scene.robot->x_m, scene.robot->y_m,
                  scene.robot->heading_rad * 180 / 3.14159265358979);
    } else {
      std::printf("not seen");
    }
    std::printf(", %zu cubes, %zu delivered%s%s\n", scene.cubes.size(), scene.delivered_cubes.size(),
                scene.room_frame_problem.empty() ? "" : "; room frame: ", scene.room_frame_problem.c_str());
  }
  std::printf("wrote %d tracking view(s) to %s\n", written, out_dir.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "sam_bridge_tool: tag sheets, camera calibration, tag detection and tracking views for the robot bridge"};
  app.require_subcommand(1);

  std::string layout_path, tags_out, tags_format = "both", page = "a4";
  double dpi = 300;
  CLI::App* tags = app.add_subcommand("tags", "print a tag layout's corner, robot and cube tags at exact size");
  tags->add_option("--layout", layout_path, "tag layout YAML")->required();
  tags->add_option("--out", tags_out, "output folder")->required();
  tags->add_option("--dpi", dpi, "print resolution, dots per inch")->check(sam::cli::FiniteRange(72.0, 1200.0));
  tags->add_option("--format", tags_format, "png, pdf or both")->check(CLI::IsMember({"png", "pdf", "both"}));
  tags->add_option("--page", page, "a4 or letter")->check(CLI::IsMember({"a4", "letter"}));

  std::string images_dir, board_kind = "chessboard", calibration_out;
  CalibrationBoard board;
  CLI::App* calibrate = app.add_subcommand("calibrate", "calibrate a camera from chessboard or ChArUco photographs");
  calibrate->add_option("--images", images_dir, "folder of photographs of the board")->required();
  calibrate->add_option("--board", board_kind, "chessboard or charuco")
      ->check(CLI::IsMember({"chessboard", "charuco"}));
  calibrate->add_option("--squares-x", board.squares_x, "squares along the board's width")->check(CLI::Range(3, 100));
  calibrate->add_option("--squares-y", board.squares_y, "squares along the board's height")->check(CLI::Range(3, 100));
  calibrate->add_option("--square-m", board.square_m, "square side, metres")->check(sam::cli::FiniteRange(1e-4, 10.0));
  calibrate->add_option("--marker-m", board.marker_m, "ChArUco marker side, metres")
      ->check(sam::cli::FiniteRange(1e-4, 10.0));
  calibrate->add_option("--dictionary", board.dictionary, "ChArUco ArUco dictionary")
      ->check(CLI::IsMember(CharucoDictionaryNames()));
  calibrate->add_option("--out", calibration_out, "calibration YAML to write")->required();

  std::string image_path, family = "tag36h11";
  double decimate = 1.0;
  CLI::App* detect = app.add_subcommand("detect", "print the AprilTags in an image as one JSON object");
  detect->add_option("--image", image_path, "image file")->required();
  detect->add_option("--family", family, "tag family")->check(CLI::IsMember(TagFamily::Names()));
  detect->add_option("--decimate", decimate, "quad decimation, >= 1")->check(sam::cli::FiniteRange(1.0, 16.0));

  std::string config_path, station_name, track_out;
  int frames = 100;
  CLI::App* track = app.add_subcommand("track", "write a station's tracking view, frame by frame, as images");
  track->add_option("--config", config_path, "bridge config YAML")->required();
  track->add_option("--station", station_name, "station name (default: the first)");
  track->add_option("--out", track_out, "output folder")->required();
  track->add_option("--frames", frames, "frames to write; 0 = until the source ends")->check(CLI::NonNegativeNumber);

  if (const auto exit_code = sam::cli::ParseFlags(app, argc, argv)) return *exit_code;
  try {
    if (*tags) RunTags(layout_path, tags_out, dpi, tags_format, page);
    if (*calibrate) {
      board.kind = board_kind == "charuco" ? CalibrationBoardKind::kCharuco : CalibrationBoardKind::kChessboard;
      RunCalibrate(images_dir, board, calibration_out);
    }
    if (*detect) RunDetect(image_path, family, decimate);
    if (*track) RunTrack(config_path, station_name, track_out, frames);
  } catch (const CameraError& error) {  // an image or video the user named that cannot be read
    std::cerr << "sam_bridge_tool: " << error.what() << std::endl;
    return sam::cli::kExitBadInput;
  } catch (const std::exception& error) {  // InputError and ConfigError are std::invalid_argument
    std::cerr << "sam_bridge_tool: " << error.what() << std::endl;
    return sam::cli::ExitCodeFor(error);
  }
  return sam::cli::kExitSuccess;
}
