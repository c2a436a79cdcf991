#include "server/sim/state.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>

#include "server/sim/actions.h"
#include "server/sim/constants.h"

namespace sam::sim {
namespace {

constexpr std::size_t kChannelSize = static_cast<std::size_t>(kLocalMapSize_px) * kLocalMapSize_px;

// Distances are in metres divided by the crop diagonal (sqrt(2) m), then scaled.
const double kCropDiagonal_m = std::sqrt(2.0) * kLocalMapWidth_m;

void ShiftMinimumToZero(float* channel) {
  const float minimum = *std::min_element(channel, channel + kChannelSize);
  for (std::size_t k = 0; k < kChannelSize; ++k) channel[k] -= minimum;
}

}  // namespace

std::vector<std::string> ChannelNames(const EnvConfig& config) {
  std::vector<std::string> names = {"overhead_map", "robot"};
  if (config.use_shortest_path_channel) names.push_back("shortest_path_from_robot");
  if (config.use_shortest_path_to_receptacle_channel) names.push_back("shortest_path_to_receptacle");
  if (config.use_distance_to_receptacle_channel) names.push_back("distance_to_receptacle");
  if (config.use_position_channel) {
    names.push_back("position_x");
    names.push_back("position_y");
  }
  return names;
}

const std::vector<float>& RobotChannel() {
  static const std::vector<float> channel = [] {
    std::vector<float> disk(kChannelSize, 0.0f);
    const int diameter_px = static_cast<int>(2 * kRobotRadius_m * kPixelsPerMeter);
    const double center = kLocalMapSize_px / 2.0;
    const int start = static_cast<int>(std::floor(center - diameter_px / 2.0));
    for (int i = start; i < start + diameter_px; ++i) {
      for (int j = start; j < start + diameter_px; ++j) {
        if (std::hypot(i + 0.5 - center, j + 0.5 - center) < diameter_px / 2.0) {
          disk[static_cast<std::size_t>(i) * kLocalMapSize_px + j] = 1.0f;
        }
      }
    }
    return disk;
  }();
  return channel;
}

StateBuilder::StateBuilder(const EnvConfig& config, const MapGeometry& geometry, Vec2 receptacle_center)
    : config_(config),
      geometry_(geometry),
      receptacle_center_(receptacle_center),
      num_channels_(static_cast<int>(ChannelNames(config).size())) {}

void StateBuilder::DistanceChannel(const Grid<float>& distance_px, double scale, float* out) const {
  const double factor = scale / (kPixelsPerMeter * kCropDiagonal_m);
  const auto& indices = crop_.global_indices();
  for (std::size_t k = 0; k < kChannelSize; ++k) {
    const std::int32_t index = indices[k];
    // Unreachable and occupied pixels read 0, as in the authors' release.
    const float d =
        index == LocalCrop::kOutside ? ShortestPathField::kUnreachable : distance_px[static_cast<std::size_t>(index)];
    out[k] = d == ShortestPathField::kUnreachable ? 0.0f : static_cast<float>(d * factor);
  }
  ShiftMinimumToZero(out);
}

void StateBuilder::EuclideanToReceptacleChannel(float* out) const {
  const double factor = config_.distance_to_receptacle_channel_scale / kCropDiagonal_m;
  const auto& indices = crop_.global_indices();
  for (std::size_t k = 0; k < kChannelSize; ++k) {
    const std::int32_t index = indices[k];
    if (index == LocalCrop::kOutside) {
      out[k] = 0.0f;
      continue;
    }
    const Pixel pixel{index / geometry_.cols(), index % geometry_.cols()};
    out[k] = static_cast<float>(Distance(geometry_.PixelCenter(pixel), receptacle_center_) * factor);
  }
  ShiftMinimumToZero(out);
}

void StateBuilder::Build(const Pose2& robot, const OverheadMap& maps, const ShortestPathField* robot_field,
                         const ShortestPathField* receptacle_field, Observation& out) {
  out.channels = num_channels_;
  out.height = kLocalMapSize_px;
  out.width = kLocalMapSize_px;
  out.data.resize(static_cast<std::size_t>(num_channels_) * kChannelSize);
  crop_.SetPose(geometry_, robot);

  float* channel = out.data.data();
  crop_.Sample(maps.overhead(), channel);
  channel += kChannelSize;
  std::memcpy(channel, RobotChannel().data(), kChannelSize * sizeof(float));
  channel += kChannelSize;
  if (config_.use_shortest_path_channel) {
    assert(robot_field != nullptr && robot_field->valid());
    DistanceChannel(robot_field->distances_px(), config_.shortest_path_channel_scale, channel);
    channel += kChannelSize;
  }
  if (config_.use_shortest_path_to_receptacle_channel) {
    assert(receptacle_field != nullptr && receptacle_field->valid());
    DistanceChannel(receptacle_field->distances_px(), config_.shortest_path_channel_scale, channel);
    channel += kChannelSize;
  }
  if (config_.use_distance_to_receptacle_channel) {
    EuclideanToReceptacleChannel(channel);
    channel += kChannelSize;
  }
  if (config_.use_position_channel) {
    for (int i = 0; i < kLocalMapSize_px; ++i) {
      for (int j = 0; j < kLocalMapSize_px; ++j) {
        const Vec2 offset = PixelToRobotFrameOffset(i, j);
        const std::size_t k = static_cast<std::size_t>(i) * kLocalMapSize_px + j;
        channel[k] = static_cast<float>(offset.x_m * config_.position_channel_scale);
        channel[kChannelSize + k] = static_cast<float>(offset.y_m * config_.position_channel_scale);
      }
    }
  }
}

}  // namespace sam::sim
