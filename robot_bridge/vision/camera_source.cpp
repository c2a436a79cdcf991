#include "robot_bridge/vision/camera_source.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <vector>

#include "robot_bridge/vision/vision_errors.h"

namespace sam::bridge {
namespace {

cv::Mat ToBgr(const cv::Mat& image) {
  if (image.channels() == 3) return image;
  cv::Mat bgr;
  cv::cvtColor(image, bgr, image.channels() == 4 ? cv::COLOR_BGRA2BGR : cv::COLOR_GRAY2BGR);
  return bgr;
}

class ImageFolderSource final : public CameraSource {
 public:
  ImageFolderSource(const std::filesystem::path& folder, double frames_per_s)
      : folder_(folder), frames_per_s_(frames_per_s) {
    static constexpr std::array<const char*, 9> kExtensions = {".png",  ".jpg", ".jpeg", ".bmp", ".tif",
                                                               ".tiff", ".pgm", ".ppm",  ".webp"};
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error)) {
      throw CameraError("image folder '" + folder.string() + "' does not exist or is not a folder");
    }
    for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
      std::string extension = entry.path().extension().string();
      std::transform(extension.begin(), extension.end(), extension.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      if (entry.is_regular_file() &&
          std::find(kExtensions.begin(), kExtensions.end(), extension) != kExtensions.end()) {
        files_.push_back(entry.path());
      }
    }
    if (error) throw CameraError("cannot list image folder '" + folder.string() + "': " + error.message());
    if (files_.empty()) {
      throw CameraError("image folder '" + folder.string() +
                        "' holds no images (.png, .jpg, .bmp, .tif, .pgm, .ppm, .webp)");
    }
    std::sort(files_.begin(), files_.end());
  }

  std::optional<CameraFrame> Read() override {
    if (next_ >= files_.size()) return std::nullopt;
    const std::filesystem::path& file = files_[next_];
    const cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw CameraError("cannot decode image '" + file.string() + "'");
    CameraFrame frame{image, static_cast<double>(next_) / frames_per_s_};
    ++next_;
    return frame;
  }

  std::string Describe() const override { return "image folder " + folder_.string(); }

 private:
  std::filesystem::path folder_;
  double frames_per_s_;
  std::vector<std::filesystem::path> files_;
  std::size_t next_ = 0;
};

class VideoCaptureSource final : public CameraSource {
 public:
  VideoCaptureSource(const CameraConfig& config, std::function<double()> now_s)
      : description_(DescribeCameraSource(config)),
        live_(config.kind != CameraSourceKind::kVideoFile),
        frames_per_s_(config.frames_per_s),
        now_s_(std::move(now_s)) {
    const bool opened = config.kind == CameraSourceKind::kDeviceIndex
                            ? capture_.open(config.device_index, cv::CAP_ANY)
                            : capture_.open(config.path.string(), cv::CAP_ANY);
    if (!opened || !capture_.isOpened()) throw CameraError("cv::VideoCapture cannot open " + description_);
    if (config.width_px) {
      capture_.set(cv::CAP_PROP_FRAME_WIDTH, *config.width_px);
      capture_.set(cv::CAP_PROP_FRAME_HEIGHT, *config.height_px);
    }
  }

  std::optional<CameraFrame> Read() override {
    cv::Mat image;
    if (!capture_.read(image) || image.empty()) {
      if (live_) throw CameraError(description_ + " delivered no frame");
      return std::nullopt;
    }
    const double stamp_s = live_ ? now_s_() : static_cast<double>(frame_index_) / frames_per_s_;
    ++frame_index_;
    return CameraFrame{ToBgr(image), stamp_s};
  }

  std::string Describe() const override { return description_; }

 private:
  std::string description_;
  bool live_;
  double frames_per_s_;
  std::function<double()> now_s_;
  cv::VideoCapture capture_;
  long frame_index_ = 0;
};

}  // namespace

std::unique_ptr<CameraSource> OpenCameraSource(const CameraConfig& config, std::function<double()> now_s) {
  if (config.kind == CameraSourceKind::kImageFolder) {
    return std::make_unique<ImageFolderSource>(config.path, config.frames_per_s);
  }
  return std::make_unique<VideoCaptureSource>(config, std::move(now_s));
}

}  // namespace sam::bridge
