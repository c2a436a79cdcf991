// The state tensor (docs/SIMULATION.md, "State channels, in order"): local overhead map, robot disk, shortest-path
// distance from the robot, distance to the receptacle (shortest-path or Euclidean), and the steering baseline's
// position channels, in that order, each 96x96.
#pragma once

#include <string>
#include <vector>

#include "server/sim/config.h"
#include "server/sim/environment.h"
#include "server/sim/local_crop.h"
#include "server/sim/overhead_map.h"
#include "server/sim/shortest_path_field.h"

namespace sam::sim {

std::vector<std::string> ChannelNames(const EnvConfig& config);

// The filled disk of the robot's footprint at the crop centre.
const std::vector<float>& RobotChannel();

class StateBuilder {
 public:
  StateBuilder(const EnvConfig& config, const MapGeometry& geometry, Vec2 receptacle_center);

  // Writes the state for a robot at `robot`. The fields are needed only for the channels that
  // use them (robot_field: shortest path from the robot; receptacle_field: to the receptacle).
  void Build(const Pose2& robot, const OverheadMap& maps, const ShortestPathField* robot_field,
             const ShortestPathField* receptacle_field, Observation& out);

 private:
  void DistanceChannel(const Grid<float>& distance_px, double scale, float* out) const;
  void EuclideanToReceptacleChannel(float* out) const;

  EnvConfig config_;
  MapGeometry geometry_;
  Vec2 receptacle_center_;
  LocalCrop crop_;
  int num_channels_ = 0;
};

}  // namespace sam::sim
