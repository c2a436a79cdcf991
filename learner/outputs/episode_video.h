// Episode video of the true scene from above (room, receptacle, obstacles, cubes, robot and its
// trajectory), like the paper's Fig. 10: an MP4 when OpenCV can encode one, else PNG frames.
#pragma once

#include <memory>
#include <string>

#include "server/sim/environment.h"

namespace sam::learner {

class EpisodeVideo {
 public:
  // Writes `<path_stem>.mp4`, or `<path_stem>_frames/frame_00000.png`... if MP4 is unavailable.
  explicit EpisodeVideo(std::string path_stem, int pixels_per_metre = 400, double frames_per_s = 4.0);
  ~EpisodeVideo();
  void AddFrame(const sim::SceneSnapshot& scene);
  // Returns the path written (the .mp4 file or the frames directory).
  std::string Finish();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sam::learner
