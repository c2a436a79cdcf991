#include "learner/outputs/episode_video.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "server/pictures/pictures.h"

namespace sam::learner {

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

EpisodeVideo::EpisodeVideo(std::string path_stem, int pixels_per_metre, double frames_per_s)
    : impl_(std::make_unique<Impl>()) {
  impl_->stem = std::move(path_stem);
  impl_->ppm = pixels_per_metre;
  impl_->fps = frames_per_s;
}

EpisodeVideo::~EpisodeVideo() = default;

void EpisodeVideo::AddFrame(const sim::SceneSnapshot& scene) {
  impl_->trajectory.push_back(scene.robot.position());
  const cv::Mat image = pictures::ScenePicture(scene, impl_->trajectory, impl_->ppm);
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
    pictures::WriteImage((std::filesystem::path(impl_->frames_dir) / name).string(), image);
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
