#include "learner/outputs/q_map_picture.h"

#include <fstream>
#include <stdexcept>

#include "server/pictures/pictures.h"

namespace sam::learner {

Picture StateAndQMapPicture(const sim::Observation& state, const std::vector<float>& q_values, int chosen_action,
                            int scale) {
  const cv::Mat image = pictures::StateBesideQValuePicture(
      state, q_values, pictures::ActionPixel{chosen_action / state.width, chosen_action % state.width}, scale);
  return Picture{image.rows, image.cols, 3, pictures::EncodePng(image)};
}

void WritePicture(const Picture& picture, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(picture.png.data()), static_cast<std::streamsize>(picture.png.size()));
  if (!out) throw std::runtime_error("cannot write picture '" + path + "'");
}

}  // namespace sam::learner
