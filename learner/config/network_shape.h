// The layers of a Q-network, independent of LibTorch: the paper's fully convolutional ResNet-18,
// a "small" variant with the same computation at fewer channels, and "unet", an encoder-decoder
// made for CPUs (strided stages down to 6x6 for the receptive field, a decoder with skips back up
// to 48x48 for the detail), about half the small network's training cost.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace sam::learner {

enum class NetworkHead {
  kDenseActionMap,  // 1x1 convs + two bilinear x2 upsamplings: one Q value per pixel
  kSteering,        // global average pool + fully connected layer: one Q value per command
};

enum class NetworkTopology {
  kResNet,  // the paper's: 7x7 stride-2 stem, max-pool, four stages at 24x24, the head at 24x24
  kUNet,    // four stride-2 stages (48, 24, 12, 6), decoder with skips to 48, bilinear x2 to 96
};

struct NetworkShape {
  NetworkTopology topology = NetworkTopology::kResNet;
  NetworkHead head = NetworkHead::kDenseActionMap;
  int input_channels = 4;
  int stem_channels = 64;                                // 7x7 stride-2 conv
  std::array<int, 4> stage_channels{64, 128, 256, 512};  // two BasicBlocks each, all stride 1
  std::array<int, 2> head_channels{128, 32};             // dense head: 1x1 convs before the last
  int num_outputs = 1;                                   // dense: Q channels (1); steering: commands
  // kUNet: the widths at 48x48, 24x24, 12x12 and 6x6 (the stem and head widths above are unused).
  std::array<int, 4> unet_channels{16, 32, 48, 64};
};

// size: "paper", "small" or "unet"; throws std::invalid_argument naming the size otherwise.
NetworkShape MakeNetworkShape(std::string_view size, NetworkHead head, int input_channels, int num_outputs);

}  // namespace sam::learner
