// The layer widths of a Q-network, independent of LibTorch: the paper's fully convolutional
// ResNet-18 and a "small" variant with the same computation at fewer channels.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace sam::learner {

enum class NetworkHead {
  kDenseActionMap,  // 1x1 convs + two bilinear x2 upsamplings: one Q value per pixel
  kSteering,        // global average pool + fully connected layer: one Q value per command
};

struct NetworkShape {
  NetworkHead head = NetworkHead::kDenseActionMap;
  int input_channels = 4;
  int stem_channels = 64;                                // 7x7 stride-2 conv
  std::array<int, 4> stage_channels{64, 128, 256, 512};  // two BasicBlocks each, all stride 1
  std::array<int, 2> head_channels{128, 32};             // dense head: 1x1 convs before the last
  int num_outputs = 1;                                   // dense: Q channels (1); steering: commands
};

// size: "paper" or "small"; throws std::invalid_argument naming the size otherwise.
NetworkShape MakeNetworkShape(std::string_view size, NetworkHead head, int input_channels, int num_outputs);

}  // namespace sam::learner
