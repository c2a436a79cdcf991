// Actions: pixel -> blade target decoding, steering commands, fixed step size, the
// clamp to the room, and waypoint planning (straight line or simplified shortest path).
#pragma once

#include <vector>

#include "server/sim/config.h"
#include "server/sim/configuration_space.h"
#include "server/sim/geometry.h"
#include "server/sim/shortest_path_field.h"

namespace sam::sim {

int NumActions(const EnvConfig& config);

// Offset of the blade target of pixel (row, col) in the robot frame: x to the right, y forward.
Vec2 PixelToRobotFrameOffset(int row, int col);

// Steering command `action` of `num_turns` turns the robot by this much before it drives
// (counter-clockwise, from straight ahead): command 0 is a quarter turn left, then clockwise in
// equal steps. SteeringCommandNearest is its inverse: the command whose turn is closest.
double SteeringTurn_rad(int action, int num_turns);
int SteeringCommandNearest(double turn_rad, int num_turns);

// Where the blade should end up for `action` from `robot`, clamped to the room.
Vec2 DecodeBladeTarget(const EnvConfig& config, int action, const Pose2& robot);

// Robot-origin waypoints with the heading of each segment; the last waypoint is pulled back by
// the robot radius so that the blade reaches the target.
struct Waypoints {
  std::vector<Vec2> positions;       // [0] is the start
  std::vector<double> headings_rad;  // headings_rad[k] is the heading of segment k-1 -> k ([0] unused)
  int last_move_sign = 1;            // -1: back up to the last waypoint
  bool straight_line = true;
};

// Plans from `robot` to `blade_target`. With shortest-path movement, `robot_field` must be the
// field from the robot's (snapped) pixel over `cspace`.
Waypoints PlanWaypoints(const EnvConfig& config, const Pose2& robot, Vec2 blade_target,
                        const ConfigurationSpace& cspace, const ShortestPathField* robot_field);

// The grid shortest path from `source` to `target` as positions (source and target exact), or
// {source, target} when the straight line is clear (if `check_straight`) or target is unreachable.
std::vector<Vec2> ShortestPathPositions(Vec2 source, Vec2 target, const ConfigurationSpace& cspace,
                                        const ShortestPathField& source_field, bool check_straight,
                                        bool* straight_line);

}  // namespace sam::sim
