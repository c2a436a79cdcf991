// Runs the sam_bridge_tool binary on files written here and checks what it writes and prints.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/robot_bridge/vision/synthetic_scene.h"

#include "robot_bridge/vision/apriltag_detector.h"
#include "robot_bridge/vision/camera_intrinsics.h"
#include "robot_bridge/vision/tag_layout.h"
#include "tests/robot_bridge/vision/calibration_views.h"
#include "tests/robot_bridge/vision/synthetic_scene.h"

namespace sam::bridge {
namespace {

namespace fs = std::filesystem;

struct ToolRun {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

fs::path Folder(const std::string& name) {
  const fs::path folder = fs::path(testing::TempDir()) / ("bridge_tool_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

ToolRun Tool(const std::string& arguments) {
  // Named after this process: ctest runs the tool tests in parallel, each in its own process, and
  // shared names let one test read another's output (a failure seen on a fresh CI machine).
  const fs::path folder = fs::path(testing::TempDir());
  const std::string run = std::to_string(::getpid());
  const fs::path out = folder / ("bridge_tool_stdout_" + run + ".txt");
  const fs::path err = folder / ("bridge_tool_stderr_" + run + ".txt");
  const std::string command =
      std::string(SAM_BRIDGE_TOOL) + " " + arguments + " > " + out.string() + " 2> " + err.string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadAll(out), ReadAll(err)};
}

constexpr const char* kLayout = testing_scene::kLayoutYaml;

TEST(SamBridgeToolTest, TagsPrintsEveryTagAtItsExactSizeAsPngAndPdf) {
  const fs::path folder = Folder("tags");
  std::ofstream(folder / "tags.yaml") << kLayout;
  const ToolRun run =
      Tool("tags --layout " + (folder / "tags.yaml").string() + " --out " + (folder / "out").string() + " --dpi 300");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("tag36h11 tags at 300 dpi"), std::string::npos) << run.out;
  const std::string pdf = ReadAll(folder / "out" / "tags.pdf");
  EXPECT_EQ(pdf.rfind("%PDF-1.4", 0), 0u);
  EXPECT_NE(pdf.find("/MediaBox [0 0 595.2000 841.9200]"), std::string::npos) << "A4 at 300 dpi: 2480 x 3508 px";
  EXPECT_EQ(pdf.substr(pdf.size() - 6), "%%EOF\n");

  const std::string png = ReadAll(folder / "out" / "tags_page1.png");
  ASSERT_GT(png.size(), 40u);
  EXPECT_EQ(png.substr(37, 4), "pHYs");  // right after the header, 11811 px per metre
  // Every tag is on a page, each black square as wide as its size at 300 dpi.
  AprilTagDetector detector({.decimate = 2.0});
  std::map<int, double> width_px;
  int pages = 0;
  for (const auto& entry : fs::directory_iterator(folder / "out")) {
    if (entry.path().extension() != ".png") continue;
    const cv::Mat page = cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE);
    ASSERT_EQ(page.size(), cv::Size(2480, 3508));
    for (const TagDetection& d : detector.Detect(page)) width_px[d.id] = cv::norm(d.corners_px[1] - d.corners_px[0]);
    ++pages;
  }
  EXPECT_NE(pdf.find("/Count " + std::to_string(pages)), std::string::npos);

  // The cross-reference table points at every object, and page 1's image is page 1's pixels.
  const std::size_t xref = std::stoul(pdf.substr(pdf.rfind("startxref\n") + 10));
  ASSERT_EQ(pdf.compare(xref, 5, "xref\n"), 0);
  std::istringstream table(pdf.substr(xref + 5));
  int first = 0, count = 0;
  table >> first >> count;
  EXPECT_EQ(count, 2 + 3 * pages + 1);
  std::string offset, generation, kind;
  table >> offset >> generation >> kind;  // the free head entry
  for (int object = 1; object < count; ++object) {
    table >> offset >> generation >> kind;
    EXPECT_EQ(pdf.compare(std::stoul(offset), std::to_string(object).size() + 6, std::to_string(object) + " 0 obj"), 0)
        << "object " << object;
  }
  const std::size_t stream = pdf.find("stream\n", pdf.find("/Subtype /Image")) + 7;
  const std::size_t length_at = pdf.find("/Length ", pdf.find("/Subtype /Image")) + 8;
  const std::size_t length = std::stoul(pdf.substr(length_at));
  const cv::Mat page1 = cv::imread((folder / "out" / "tags_page1.png").string(), cv::IMREAD_GRAYSCALE);
  std::vector<unsigned char> pixels(page1.total());
  uLongf size = pixels.size();
  ASSERT_EQ(uncompress(pixels.data(), &size, reinterpret_cast<const Bytef*>(pdf.data() + stream), length), Z_OK);
  ASSERT_EQ(size, page1.total());
  EXPECT_EQ(std::memcmp(pixels.data(), page1.data, size), 0);
  EXPECT_EQ(width_px.size(), 15u);
  const double px_per_m = 300 / 0.0254;
  EXPECT_NEAR(width_px[0], 0.06 * px_per_m, 1.5);
  EXPECT_NEAR(width_px[10], 0.04 * px_per_m, 1.5);
  EXPECT_NEAR(width_px[27], 0.032 * px_per_m, 1.5);
}

TEST(SamBridgeToolTest, DetectPrintsOneJsonObjectWithTheTagsOfAPhotograph) {
  const std::string photo = std::string(SAM_VISION_TEST_DATA) + "/33369213973_9d9bb4cc96_c.jpg";
  const ToolRun run = Tool("detect --image " + photo + " --family tag36h11 --decimate 1");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json json = nlohmann::json::parse(run.out);
  ASSERT_EQ(json.size(), 1u);
  const nlohmann::json& detections = json.at("detections");
  EXPECT_EQ(detections.size(), 12u);  // as data/33369213973_9d9bb4cc96_c.txt lists
  for (const nlohmann::json& d : detections) {
    EXPECT_EQ(d.at("id").get<int>(), 0);
    ASSERT_EQ(d.at("corners").size(), 4u);
    EXPECT_EQ(d.at("corners")[0].size(), 2u);
    EXPECT_EQ(d.at("center").size(), 2u);
    EXPECT_GE(d.at("decision_margin").get<double>(), 0.0);
    EXPECT_LE(d.at("hamming").get<int>(), 2);
  }
}

TEST(SamBridgeToolTest, CalibrateWritesTheFileTheBridgeReads) {
  const fs::path folder = Folder("calibrate");
  const CameraIntrinsics truth = testing_scene::CalibrationCamera();
  CalibrationBoard board;
  board.squares_x = 8;
  board.squares_y = 6;
  board.square_m = 0.03;
  int index = 0;
  for (const CalibrationImage& view : testing_scene::CalibrationViews(board, truth, 8)) {
    cv::imwrite((folder / ("board_" + std::to_string(index++) + ".png")).string(), view.image);
  }
  const fs::path out = folder / "camera.yaml";
  const ToolRun run = Tool("calibrate --images " + folder.string() +
                           " --board chessboard --squares-x 8 --squares-y 6 "
                           "--square-m 0.03 --out " +
                           out.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("board found in 8 of 8 images"), std::string::npos) << run.out;
  const CameraIntrinsics found = LoadCameraIntrinsics(out);
  EXPECT_NEAR(found.camera_matrix(0, 0), truth.camera_matrix(0, 0), 6.0);
  EXPECT_EQ(found.image_size, truth.image_size);
}

TEST(SamBridgeToolTest, TrackWritesTrackingViewsOfAStation) {
  const fs::path folder = Folder("track");
  std::ofstream(folder / "tags.yaml") << kLayout;
  SaveCameraIntrinsics(folder / "camera.yaml", testing_scene::Intrinsics());
  fs::create_directories(folder / "frames");
  SyntheticTabletopCamera camera(testing_scene::Intrinsics(), testing_scene::Pose(), testing_scene::Room(),
                                 testing_scene::Layout());
  for (int i = 0; i < 3; ++i) {
    const sim::Pose2 robot{-0.2 + 0.01 * i, 0.05, 0.5};
    cv::imwrite((folder / "frames" / ("f" + std::to_string(i) + ".png")).string(),
                camera.Render(robot, {{21, {0.2, -0.1, 0.3}}}));
  }
  std::ofstream(folder / "bridge.yaml") << R"(
stations:
  - name: table-1
    room: SmallEmpty
    camera: {source: frames/, calibration: camera.yaml}
    tags: tags.yaml
    robot: {driver: simulated}
    tracking: {decimate: 1.5, cube_missing_frames: 4}
)";
  const ToolRun run = Tool("track --config " + (folder / "bridge.yaml").string() + " --station table-1 --out " +
                           (folder / "views").string() + " --frames 5");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::size_t line = run.out.find("frame 0 ");
  ASSERT_NE(line, std::string::npos) << run.out;
  double x_m = 0, y_m = 0, heading_deg = 0;
  int tags = 0, cubes = 0;
  ASSERT_EQ(std::sscanf(run.out.c_str() + line, "frame 0 t 0.000 s: %d tags, robot (%lf, %lf) m %lf deg, %d cubes",
                        &tags, &x_m, &y_m, &heading_deg, &cubes),
            5)
      << run.out;
  EXPECT_EQ(tags, 6);
  EXPECT_NEAR(x_m, -0.2, 0.002);
  EXPECT_NEAR(y_m, 0.05, 0.002);
  EXPECT_NEAR(heading_deg, 28.65, 1.0);
  EXPECT_EQ(cubes, 1);
  EXPECT_NE(run.out.find("wrote 3 tracking view(s)"), std::string::npos) << run.out;
  const cv::Mat view = cv::imread((folder / "views" / "track_000002.png").string());
  EXPECT_EQ(view.size(), cv::Size(1280, 720));

  const ToolRun unknown = Tool("track --config " + (folder / "bridge.yaml").string() + " --station table-2 --out " +
                               (folder / "views").string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("no station named 'table-2' (did you mean 'table-1'?); stations: table-1"),
            std::string::npos)
      << unknown.err;

  std::string config = ReadAll(folder / "bridge.yaml");
  config.replace(config.find("decimate: 1.5"), 13, "decimate: 0.5");
  std::ofstream(folder / "bridge.yaml") << config;
  const ToolRun bad =
      Tool("track --config " + (folder / "bridge.yaml").string() + " --out " + (folder / "views").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("station 'table-1': detector decimate must be a number >= 1, got 0.5"), std::string::npos)
      << bad.err;

  // The file is read by the bridge's own reader (LoadBridgeConfig): what sam_robot_bridge refuses,
  // track refuses in the same words.
  config.replace(config.find("room: SmallEmpty"), 16, "room: SmallEmty");
  config.replace(config.find("tracking:"), 9, "trackin:");
  std::ofstream(folder / "bridge.yaml") << config;
  const ToolRun misspelt =
      Tool("track --config " + (folder / "bridge.yaml").string() + " --out " + (folder / "views").string());
  EXPECT_EQ(misspelt.exit_code, 2);
  EXPECT_NE(misspelt.err.find("bridge config '" + (folder / "bridge.yaml").string() +
                              "': station 'table-1': unknown key 'trackin' (did you mean 'tracking'?)"),
            std::string::npos)
      << misspelt.err;
  config.replace(config.find("trackin:"), 8, "tracking:");
  std::ofstream(folder / "bridge.yaml") << config;
  const ToolRun preset =
      Tool("track --config " + (folder / "bridge.yaml").string() + " --out " + (folder / "views").string());
  EXPECT_EQ(preset.exit_code, 2);
  EXPECT_NE(preset.err.find("station 'table-1': room must be one of SmallEmpty, "), std::string::npos) << preset.err;
  EXPECT_NE(preset.err.find("got 'SmallEmty' (did you mean 'SmallEmpty'?)"), std::string::npos) << preset.err;
}

TEST(SamBridgeToolTest, BadInputExitsWithTwoAndSaysWhatIsWrong) {
  const fs::path folder = Folder("bad");
  ToolRun run = Tool("tags --layout " + (folder / "missing.yaml").string() + " --out " + folder.string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("cannot read tag layout file"), std::string::npos) << run.err;
  run = Tool("detect --image " + (folder / "none.png").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("is not a file"), std::string::npos) << run.err;
  run = Tool("detect --image x.png --family tag99");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--family"), std::string::npos) << run.err;
  run = Tool("calibrate --images " + folder.string() + " --out " + (folder / "c.yaml").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("holds no readable images"), std::string::npos) << run.err;
  run = Tool("frobnicate");
  EXPECT_EQ(run.exit_code, 2);
  run = Tool("--help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("calibrate"), std::string::npos);
}

}  // namespace
}  // namespace sam::bridge
