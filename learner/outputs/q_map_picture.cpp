#include "learner/outputs/q_map_picture.h"

#include <string_view>

#include "server/files/atomic_file.h"
#include "server/pictures/pictures.h"

namespace sam::learner {

Picture StateAndQMapPicture(const sim::Observation& state, const std::vector<float>& q_values, int chosen_action,
                            int scale) {
  const cv::Mat image = pictures::StateBesideQValuePicture(
      state, q_values, pictures::ActionPixel{chosen_action / state.width, chosen_action % state.width}, scale);
  return Picture{image.rows, image.cols, 3, pictures::EncodePng(image)};
}

void WritePicture(const Picture& picture, const std::string& path) {
  files::WriteFileAtomically(path,
                             std::string_view(reinterpret_cast<const char*>(picture.png.data()), picture.png.size()));
}

}  // namespace sam::learner
