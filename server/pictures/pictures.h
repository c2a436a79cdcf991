// Pictures people look at: the state channels side by side, a Q-value map over the overhead
// channel, and the true scene from above with the robot's path. BGR 8-bit OpenCV images.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "server/sim/environment.h"

namespace sam::pictures {

struct ActionPixel {
  int row = 0;
  int col = 0;
};

// One channel colour-mapped (jet, scaled to the channel's own range), `scale`x enlarged, the
// chosen action marked: pixel (row, col) of the state is the block at (row*scale, col*scale).
cv::Mat ChannelPicture(const sim::Observation& observation, int channel,
                       std::optional<ActionPixel> action = std::nullopt, int scale = 3);

// Every channel colour-mapped (jet, scaled to the channel's own range), side by side, each
// `scale`x enlarged, titled, with the chosen action marked on each.
cv::Mat StatePicture(const sim::Observation& observation, const std::vector<std::string>& channel_names,
                     std::optional<ActionPixel> action = std::nullopt, int scale = 3);

// A 96x96 Q-value map (row-major) in jet over the grey overhead channel, chosen pixel marked.
cv::Mat QValuePicture(const sim::Observation& observation, const std::vector<float>& q_values,
                      std::optional<ActionPixel> action = std::nullopt, int scale = 4);

// The state as the authors draw it (blue = last distance channel, green = overhead map, red =
// robot) beside its Q-value map (QValuePicture), the chosen pixel marked on both.
cv::Mat StateBesideQValuePicture(const sim::Observation& observation, const std::vector<float>& q_values,
                                 std::optional<ActionPixel> action = std::nullopt, int scale = 3);

// The room from above: floor, receptacle, obstacles, cubes, robot, and `path` (robot origins);
// even width and height, as video encoders want.
cv::Mat ScenePicture(const sim::SceneSnapshot& scene, const std::vector<sim::Vec2>& path,
                     double pixels_per_meter = 400);

// PNG bytes of an image (for TensorBoard and files); throws std::runtime_error if encoding fails.
std::vector<unsigned char> EncodePng(const cv::Mat& image);

// Writes an image in the format its extension names (.png, .jpg, ...) with files::WriteFileAtomically;
// throws std::runtime_error naming the path.
void WriteImage(const std::string& path, const cv::Mat& image);

}  // namespace sam::pictures
