// Each room as a whole against stock Bullet: the same layout and actions in a World whose physics
// extensions (server/sim/physics/) are set to Bullet's arithmetic and in a World solved by
// btMultiBodyConstraintSolver with a btMultiBodyFixedConstraint drive give the same records after
// every action, bit for bit. Both worlds form their simulation islands by contact points
// (ContactIslands): that is the room's rule for what may sleep, not a solver's arithmetic.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "server/sim/config.h"
#include "server/sim/constants.h"
#include "server/sim/layout.h"
#include "server/sim/random.h"
#include "server/sim/world.h"

namespace sam::sim {
namespace {

using physics::SolverChoice;

constexpr int kActions = 50;
constexpr std::uint64_t kLayoutSeed = 3;

// Everything a World reports after an action, each number as its bits.
struct ActionRecord {
  std::vector<std::uint64_t> bits;
  std::vector<std::string> names;  // what each entry is, for the failure message

  void Add(const std::string& name, double value) {
    bits.push_back(std::bit_cast<std::uint64_t>(value));
    names.push_back(name);
  }
};

ActionRecord Record(const World& world, int physics_steps) {
  ActionRecord record;
  const Pose2 robot = world.RobotPose();
  record.Add("robot x", robot.x_m);
  record.Add("robot y", robot.y_m);
  record.Add("robot heading", robot.heading_rad);
  record.Add("robot height", world.RobotHeight_m());
  record.Add("robot touches an obstacle", world.RobotTouchesObstacle());
  record.Add("cubes awake", world.CubesAwake());
  record.Add("physics steps", physics_steps);
  for (int c = 0; c < world.num_cubes(); ++c) {
    const std::string cube = "cube " + std::to_string(c) + " ";
    record.Add(cube + "removed", world.CubeRemoved(c));
    if (world.CubeRemoved(c)) continue;
    const BodyPose3 pose = world.CubePose(c);
    record.Add(cube + "x", pose.pose.x_m);
    record.Add(cube + "y", pose.pose.y_m);
    record.Add(cube + "heading", pose.pose.heading_rad);
    record.Add(cube + "z", pose.z_m);
  }
  return record;
}

// The index of the first entry that differs, or -1.
int FirstDifference(const ActionRecord& a, const ActionRecord& b) {
  if (a.names != b.names) return 0;
  for (std::size_t i = 0; i < a.bits.size(); ++i) {
    if (a.bits[i] != b.bits[i]) return static_cast<int>(i);
  }
  return -1;
}

// One room's layout in two worlds, stepped through the same actions.
class TwoWorlds {
 public:
  TwoWorlds(const std::string& room, SolverChoice first, SolverChoice second)
      : config_(PresetConfig(room)), layout_(Layout(config_)), first_(layout_, first), second_(layout_, second) {}

  // Settles both, then takes kActions actions in both, and returns the first action after which
  // their records differ (-1: none; 0 is the settled start), with the entry in `difference`.
  int FirstDifferingAction(std::string& difference) {
    Random settle_first(1);
    Random settle_second(1);
    const int start_steps_first = first_.SettleUntilStill(kActionPhysicsStepLimit, settle_first);
    const int start_steps_second = second_.SettleUntilStill(kActionPhysicsStepLimit, settle_second);
    if (Differ(Record(first_, start_steps_first), Record(second_, start_steps_second), difference)) return 0;
    Random actions(7);
    for (int action = 1; action <= kActions; ++action) {
      const Vec2 offset = NextOffset(actions);
      const int steps_first = Act(first_, offset, settle_first);
      const int steps_second = Act(second_, offset, settle_second);
      if (Differ(Record(first_, steps_first), Record(second_, steps_second), difference)) return action;
    }
    return -1;
  }

  // Over the actions: whether some cube was pushed off its settled place, and how many physics steps
  // the first world took.
  bool pushed_a_cube() const { return pushed_a_cube_; }
  int physics_steps() const { return physics_steps_; }

 private:
  static RoomLayout Layout(const EnvConfig& config) {
    Random random(kLayoutSeed);
    return GenerateRoomLayout(config, random);
  }

  static bool Differ(const ActionRecord& a, const ActionRecord& b, std::string& difference) {
    const int index = FirstDifference(a, b);
    if (index < 0) return false;
    difference = a.names.size() == b.names.size() && a.names == b.names
                     ? a.names[index] + ": " + std::to_string(std::bit_cast<double>(a.bits[index])) + " against " +
                           std::to_string(std::bit_cast<double>(b.bits[index])) + " (bits " +
                           std::to_string(a.bits[index]) + " against " + std::to_string(b.bits[index]) + ")"
                     : "the records name different entries (a cube removed in one world only)";
    return true;
  }

  // Where the next action heads, from the robot: 5-30 cm in any direction.
  static Vec2 NextOffset(Random& random) {
    const double angle_rad = random.Uniform(-M_PI, M_PI);
    const double distance_m = random.Uniform(0.05, 0.3);
    return Vec2{distance_m * std::cos(angle_rad), distance_m * std::sin(angle_rad)};
  }

  // A straight-line action as the environment executes one: towards the goal (the robot's position
  // plus `offset`, kept inside the room) turning at most kTurnStep_rad and driving kMoveStep_m a
  // step, until the robot gets there, stops, touches an obstacle or takes its step limit; then
  // settling, and cubes in the receptacle taken out. Returns the physics steps taken.
  int Act(World& world, Vec2 offset, Random& settle_random) {
    const Pose2 start = world.RobotPose();
    const double half_length_m = config_.room_length / 2 - kRobotRadius_m;
    const double half_width_m = config_.room_width / 2 - kRobotRadius_m;
    const Vec2 goal{std::clamp(start.x_m + offset.x_m, -half_length_m, half_length_m),
                    std::clamp(start.y_m + offset.y_m, -half_width_m, half_width_m)};
    std::vector<Vec2> cubes_before;
    for (int c = 0; c < world.num_cubes(); ++c) cubes_before.push_back(world.CubePose(c).pose.position());
    int steps = 0;
    while (steps <= kActionPhysicsStepLimit) {
      const Pose2 pose = world.RobotPose();
      const double heading_rad = std::atan2(goal.y_m - pose.y_m, goal.x_m - pose.x_m);
      const double heading_error_rad = HeadingDifference(pose.heading_rad, heading_rad);
      Pose2 target = pose;
      if (std::abs(heading_error_rad) > kTurnStep_rad) {
        target.heading_rad = WrapHeading(pose.heading_rad + std::copysign(kTurnStep_rad, heading_error_rad));
      } else if (Distance(pose.position(), goal) < kMoveStep_m) {
        target.x_m = goal.x_m;
        target.y_m = goal.y_m;
      } else {
        target.heading_rad = heading_rad;
        target.x_m += kMoveStep_m * std::cos(heading_rad);
        target.y_m += kMoveStep_m * std::sin(heading_rad);
      }
      world.Step(target, kRobotDriveForce_N);
      ++steps;
      const Pose2 after = world.RobotPose();
      if (Distance(start.position(), after.position()) > kMoveStep_m && world.RobotTouchesObstacle()) break;
      if (Distance(after.position(), pose.position()) < kNotMovingThreshold_m &&
          std::abs(HeadingDifference(pose.heading_rad, after.heading_rad)) < kNotTurningThreshold_rad) {
        break;
      }
    }
    steps += world.SettleUntilStill(kActionPhysicsStepLimit, settle_random);
    for (int c = 0; c < world.num_cubes(); ++c) {
      if (world.CubeRemoved(c)) continue;
      const Vec2 cube = world.CubePose(c).pose.position();
      if (&world == &first_ && Distance(cube, cubes_before[c]) > kCubeWidth_m / 2) pushed_a_cube_ = true;
      if (CubeInReceptacle(cube, config_.room_length, config_.room_width)) world.RemoveCube(c);
    }
    if (&world == &first_) physics_steps_ += steps;
    return steps;
  }

  EnvConfig config_;
  RoomLayout layout_;
  World first_;
  World second_;
  bool pushed_a_cube_ = false;
  int physics_steps_ = 0;
};

class WorldAgainstBullet : public ::testing::TestWithParam<std::string> {};

TEST_P(WorldAgainstBullet, TheExtensionsWithBulletsArithmeticGiveBulletsRecordsBitForBit) {
  TwoWorlds worlds(GetParam(), SolverChoice::kExtensionsWithBulletArithmetic, SolverChoice::kBullet);
  std::string difference;
  const int action = worlds.FirstDifferingAction(difference);
  ASSERT_EQ(action, -1) << "after action " << action << " (0: the settled start): " << difference;
  // And the actions did what a room's do: the robot drove and pushed cubes.
  EXPECT_GT(worlds.physics_steps(), 20 * kActions);
  EXPECT_TRUE(worlds.pushed_a_cube());
}

INSTANTIATE_TEST_SUITE_P(Rooms, WorldAgainstBullet,
                         ::testing::Values("SmallEmpty", "SmallColumns", "LargeColumns", "LargeDivider"),
                         [](const ::testing::TestParamInfo<std::string>& room) { return room.param; });

// The comparison sees a rounding: the world's own friction-cone clip (sum / magnitude, 1e-16
// relative from Bullet's atan2) parts from Bullet's records within the same actions.
TEST(WorldAgainstBullet, TheWorldsOwnConeClipPartsFromBulletsRecords) {
  TwoWorlds worlds("SmallColumns", SolverChoice::kExtensions, SolverChoice::kBullet);
  std::string difference;
  EXPECT_NE(worlds.FirstDifferingAction(difference), -1);
}

}  // namespace
}  // namespace sam::sim
