#include "server/sim/rewards.h"

#include <cassert>

#include "server/sim/constants.h"

namespace sam::sim {

bool CubeOutOfPlay(double cube_z_m) {
  return cube_z_m > kWallHeight_m + 0.49 * kCubeWidth_m || cube_z_m < kCubeWidth_m / 4;
}

std::optional<double> CubeDistanceToReceptacle_m(const EnvConfig& config, Vec2 cube, Vec2 receptacle,
                                                  const ConfigurationSpace* cspace,
                                                  const ShortestPathField* receptacle_field) {
  if (!config.use_shortest_path_partial_rewards) return Distance(cube, receptacle);
  assert(cspace != nullptr && receptacle_field != nullptr);
  const Pixel pixel = cspace->NearestFree(cspace->geometry().PositionToPixel(cube));
  if (!receptacle_field->Reachable(pixel)) return std::nullopt;
  return receptacle_field->DistancePx(pixel) / kPixelsPerMeter;
}

}  // namespace sam::sim
