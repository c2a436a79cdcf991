#include "server/sim/actions.h"

#include <cassert>
#include <cmath>

#include "server/sim/constants.h"
#include "server/sim/path_simplification.h"

namespace sam::sim {

int NumActions(const EnvConfig& config) {
  return config.use_steering_commands ? config.steering_commands_num_turns : kLocalMapSize_px * kLocalMapSize_px;
}

Vec2 PixelToRobotFrameOffset(int row, int col) {
  return {-kLocalMapWidth_m / 2 + col / kPixelsPerMeter, kLocalMapWidth_m / 2 - row / kPixelsPerMeter};
}

double SteeringTurn_rad(int action, int num_turns) {
  return std::numbers::pi / 2 - action * (2 * std::numbers::pi / num_turns);
}

int SteeringCommandNearest(double turn_rad, int num_turns) {
  const long action = std::lround((std::numbers::pi / 2 - turn_rad) * num_turns / (2 * std::numbers::pi));
  return static_cast<int>(((action % num_turns) + num_turns) % num_turns);
}

Vec2 DecodeBladeTarget(const EnvConfig& config, int action, const Pose2& robot) {
  assert(action >= 0 && action < NumActions(config));
  double distance_m = 0.0, turn_rad = 0.0;
  if (config.use_steering_commands) {
    distance_m = *config.fixed_step_size + kRobotRadius_m;
    turn_rad = SteeringTurn_rad(action, config.steering_commands_num_turns);
  } else {
    const Vec2 offset = PixelToRobotFrameOffset(action / kLocalMapSize_px, action % kLocalMapSize_px);
    distance_m = config.fixed_step_size ? *config.fixed_step_size + kRobotRadius_m : std::hypot(offset.x_m, offset.y_m);
    turn_rad = std::atan2(-offset.x_m, offset.y_m);
  }
  const double heading = WrapHeading(robot.heading_rad + turn_rad);
  const Vec2 target{robot.x_m + distance_m * std::cos(heading), robot.y_m + distance_m * std::sin(heading)};

  // Shrink the move along its direction so that the target stays inside the room.
  const double half_length = config.room_length / 2, half_width = config.room_width / 2;
  double ratio_x = 1.0, ratio_y = 1.0;
  if (std::abs(target.x_m) > half_length) {
    ratio_x = (std::copysign(half_length, target.x_m) - robot.x_m) / (target.x_m - robot.x_m);
  }
  if (std::abs(target.y_m) > half_width) {
    ratio_y = (std::copysign(half_width, target.y_m) - robot.y_m) / (target.y_m - robot.y_m);
  }
  const double ratio = std::min(ratio_x, ratio_y);
  return {robot.x_m + ratio * (target.x_m - robot.x_m), robot.y_m + ratio * (target.y_m - robot.y_m)};
}

std::vector<Vec2> ShortestPathPositions(Vec2 source, Vec2 target, const ConfigurationSpace& cspace,
                                        const ShortestPathField& source_field, bool check_straight,
                                        bool* straight_line) {
  const MapGeometry& geometry = cspace.geometry();
  const Pixel source_pixel = geometry.PositionToPixel(source);
  const Pixel target_pixel = geometry.PositionToPixel(target);
  if (straight_line != nullptr) *straight_line = true;
  if (check_straight) {
    bool clear = true;
    for (const Pixel& p : GridLine(source_pixel, target_pixel)) clear = clear && cspace.IsFreeThin(p);
    if (clear) return {source, target};
  }
  const Pixel snapped_target = cspace.NearestFree(target_pixel);
  assert(source_field.valid());
  std::vector<Pixel> dense = source_field.PathFromTarget(snapped_target);  // target ... source
  std::vector<Pixel> coarse = SimplifyPolyline(dense, 1.0);

  // Drop every waypoint whose neighbours see each other in the configuration space.
  std::vector<Pixel> kept = {coarse.front()};
  for (std::size_t k = 1; k + 1 < coarse.size(); ++k) {
    if (!LineIsFree(cspace.free(), kept.back(), coarse[k + 1])) kept.push_back(coarse[k]);
  }
  if (coarse.size() > 1) kept.push_back(coarse.back());
  if (kept.size() < 2) return {source, target};

  std::vector<Vec2> path;
  for (auto it = kept.rbegin(); it != kept.rend(); ++it) path.push_back(geometry.PixelToPosition(*it));
  path.front() = source;
  path.back() = target;
  if (straight_line != nullptr) *straight_line = false;
  return path;
}

Waypoints PlanWaypoints(const EnvConfig& config, const Pose2& robot, Vec2 blade_target,
                        const ConfigurationSpace& cspace, const ShortestPathField* robot_field) {
  Waypoints plan;
  const Vec2 start = robot.position();
  if (config.use_shortest_path_movement) {
    assert(robot_field != nullptr);
    plan.positions = ShortestPathPositions(start, blade_target, cspace, *robot_field, true, &plan.straight_line);
  } else {
    plan.positions = {start, blade_target};
  }
  std::vector<Vec2>& w = plan.positions;
  plan.headings_rad.assign(w.size(), 0.0);
  plan.headings_rad[0] = robot.heading_rad;
  for (std::size_t k = 1; k < w.size(); ++k) {
    // A zero-length segment (the robot's own pixel) keeps the heading; the authors' code turns
    // such an action to face +x (atan2(0, 0)), which no policy can mean.
    plan.headings_rad[k] = Distance(w[k - 1], w[k]) < 1e-9
                               ? plan.headings_rad[k - 1]
                               : WrapHeading(std::atan2(w[k].y_m - w[k - 1].y_m, w[k].x_m - w[k - 1].x_m));
  }

  // Pull the last waypoint back by the robot radius along the last segment (backing up if the
  // target is closer than that).
  const std::size_t last = w.size() - 1;
  const double signed_distance = Distance(w[last - 1], w[last]) - kRobotRadius_m;
  plan.last_move_sign = signed_distance < 0 ? -1 : 1;
  const double heading = plan.headings_rad[last];
  w[last] = Vec2{w[last - 1].x_m + signed_distance * std::cos(heading),
                 w[last - 1].y_m + signed_distance * std::sin(heading)};
  // Rather than drive to the second-to-last waypoint and back up, stop at the pulled-back point.
  if (w.size() > 2 && signed_distance < 0) {
    w[last - 1] = w[last];
    plan.headings_rad[last - 1] =
        WrapHeading(std::atan2(w[last - 1].y_m - w[last - 2].y_m, w[last - 1].x_m - w[last - 2].x_m));
    plan.last_move_sign = 1;
  }
  return plan;
}

}  // namespace sam::sim
