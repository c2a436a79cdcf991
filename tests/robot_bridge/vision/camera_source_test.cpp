#include "robot_bridge/vision/camera_source.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "robot_bridge/vision/vision_errors.h"

namespace sam::bridge {
namespace {

std::filesystem::path FreshFolder(const std::string& name) {
  const std::filesystem::path folder = std::filesystem::path(testing::TempDir()) / name;
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

cv::Mat Frame(int index) {
  cv::Mat image(120, 160, CV_8UC3, cv::Scalar(20, 40, 60));
  cv::rectangle(image, cv::Rect(10 + 10 * index, 30, 30, 30), cv::Scalar(250, 250, 250), cv::FILLED);
  return image;
}

// Where the bright square is: tells frames apart through lossy coding.
int SquareColumn(const cv::Mat& bgr) {
  cv::Mat gray;
  cv::extractChannel(bgr, gray, 0);
  const cv::Moments m = cv::moments(gray > 150, true);
  return static_cast<int>(std::lround(m.m10 / m.m00));
}

double NoClock() {
  ADD_FAILURE() << "files are stamped by frame index, not the clock";
  return 0.0;
}

TEST(CameraSourceTest, AnImageFolderIsReadInSortedOrderAndStampedByFrameRate) {
  const std::filesystem::path folder = FreshFolder("camera_source_folder");
  // Written out of order, and a file that is not an image.
  cv::imwrite((folder / "frame_002.png").string(), Frame(2));
  cv::imwrite((folder / "frame_000.png").string(), Frame(0));
  cv::imwrite((folder / "frame_001.jpg").string(), Frame(1));
  std::ofstream(folder / "notes.txt") << "not a frame";
  CameraConfig config;
  config.kind = CameraSourceKind::kImageFolder;
  config.path = folder;
  config.frames_per_s = 10.0;
  auto source = OpenCameraSource(config, NoClock);
  EXPECT_EQ(source->Describe(), "image folder " + folder.string());
  for (int index = 0; index < 3; ++index) {
    const std::optional<CameraFrame> frame = source->Read();
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(frame->bgr.type(), CV_8UC3);
    EXPECT_DOUBLE_EQ(frame->stamp_s, index * 0.1);
    EXPECT_EQ(SquareColumn(frame->bgr), 25 + 10 * index);
  }
  EXPECT_FALSE(source->Read().has_value());
}

TEST(CameraSourceTest, AVideoFileWrittenWithVideoWriterIsReadBack) {
  const std::filesystem::path path = FreshFolder("camera_source_video") / "clip.avi";
  {
    cv::VideoWriter writer(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(160, 120));
    ASSERT_TRUE(writer.isOpened());
    for (int index = 0; index < 6; ++index) writer.write(Frame(index));
  }
  CameraConfig config;
  config.kind = CameraSourceKind::kVideoFile;
  config.path = path;
  config.frames_per_s = 25.0;
  auto source = OpenCameraSource(config, NoClock);
  int count = 0;
  while (const std::optional<CameraFrame> frame = source->Read()) {
    EXPECT_EQ(frame->bgr.size(), cv::Size(160, 120));
    EXPECT_DOUBLE_EQ(frame->stamp_s, count / 25.0);
    EXPECT_NEAR(SquareColumn(frame->bgr), 25 + 10 * count, 1);
    ++count;
  }
  EXPECT_EQ(count, 6);
}

TEST(CameraSourceTest, SourcesThatCannotBeOpenedAreNamed) {
  CameraConfig folder;
  folder.kind = CameraSourceKind::kImageFolder;
  folder.path = FreshFolder("camera_source_empty");
  try {
    OpenCameraSource(folder, NoClock);
    FAIL();
  } catch (const CameraError& error) {
    EXPECT_NE(std::string(error.what()).find("holds no images"), std::string::npos) << error.what();
  }
  folder.path /= "missing";
  EXPECT_THROW(OpenCameraSource(folder, NoClock), CameraError);

  CameraConfig video;
  video.kind = CameraSourceKind::kVideoFile;
  video.path = folder.path / "nothing.mp4";
  try {
    OpenCameraSource(video, NoClock);
    FAIL();
  } catch (const CameraError& error) {
    EXPECT_EQ(std::string(error.what()), "cv::VideoCapture cannot open video file " + video.path.string());
  }

  const std::filesystem::path broken = FreshFolder("camera_source_broken");
  std::ofstream(broken / "frame.png") << "not a png";
  folder.path = broken;
  auto source = OpenCameraSource(folder, NoClock);
  EXPECT_THROW(source->Read(), CameraError);
}

}  // namespace
}  // namespace sam::bridge
