#include "learner/config/network_shape.h"

#include <stdexcept>

namespace sam::learner {

NetworkShape MakeNetworkShape(std::string_view size, NetworkHead head, int input_channels, int num_outputs) {
  NetworkShape shape;
  shape.head = head;
  shape.input_channels = input_channels;
  shape.num_outputs = num_outputs;
  if (size == "paper") return shape;
  if (size == "small") {
    // Same topology, a quarter to an eighth of the widths: ~1/40 of the paper's FLOPs.
    shape.stem_channels = 16;
    shape.stage_channels = {16, 16, 32, 32};
    shape.head_channels = {16, 8};
    return shape;
  }
  if (size == "unet") {
    shape.topology = NetworkTopology::kUNet;
    return shape;
  }
  throw std::invalid_argument("unknown network size '" + std::string(size) + "' (allowed: paper, small, unet)");
}

}  // namespace sam::learner
