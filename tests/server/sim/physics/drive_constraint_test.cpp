#include "server/sim/physics/drive_constraint.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>

#include "tests/server/sim/physics/bullet_test_scene.h"

namespace sam::sim::physics {
namespace {

btMatrix3x3 YawBasis(double yaw_rad) { return btMatrix3x3(btQuaternion(btVector3(0, 0, 1), yaw_rad)); }

// A two-part body like the robot, driven by `Drive` as the room drives the robot: the constraint
// re-aimed every physics step at the body's pose 5 mm ahead and 15 degrees on, with a limited
// impulse.
template <typename Drive>
class DrivenBody {
 public:
  explicit DrivenBody(bool can_sleep = false) {
    scene_.AddFloor();
    body_ =
        scene_.AddTwoPartBody(btVector3(0.05, 0.04, 0.02), 0.1, btVector3(0, 0, 0.0205), btVector3(0.01, 0.04, 0.015),
                              0.05, btVector3(0.055, 0, 0.005), btQuaternion(btVector3(0, 0, 1), 0.3), 0.5, can_sleep);
    if constexpr (std::is_same_v<Drive, DriveConstraint>) {
      drive_ = std::make_unique<DriveConstraint>(body_, -1, btVector3(0, 0, 0), body_->getBasePos(), YawBasis(0),
                                                 YawBasis(0));
    } else {
      drive_ = std::make_unique<btMultiBodyFixedConstraint>(body_, -1, static_cast<btRigidBody*>(nullptr),
                                                            btVector3(0, 0, 0), body_->getBasePos(), YawBasis(0),
                                                            YawBasis(0));
    }
    drive_->setMaxAppliedImpulse(10 * kTestTimeStep_s);
    scene_.AddConstraint(drive_.get());
  }

  void Step(bool turn) {
    const btVector3 position = body_->getBasePos();
    const double yaw_rad = Yaw();
    if (turn) {
      drive_->setFrameInB(YawBasis(yaw_rad + 15 * M_PI / 180));
    } else {
      drive_->setPivotInB(position + 0.005 * btVector3(std::cos(yaw_rad), std::sin(yaw_rad), 0));
      drive_->setFrameInB(YawBasis(yaw_rad));
    }
    scene_.Step();
  }

  double Yaw() const {
    const btMatrix3x3 world_from_base(body_->getWorldToBaseRot().inverse());
    return std::atan2(world_from_base[1][0], world_from_base[0][0]);
  }

  const btMultiBody& body() const { return *body_; }

 private:
  std::unique_ptr<btMultiBodyFixedConstraint> drive_;
  BulletTestScene<btMultiBodyConstraintSolver> scene_;
  btMultiBody* body_ = nullptr;
};

// Drives both for 480 steps, alternating straight stretches and turns, and asserts the same bits
// on every step; returns how far `ours` got from the start and how far it turned.
void ExpectBulletsBits(DrivenBody<btMultiBodyFixedConstraint>& bullet, DrivenBody<DriveConstraint>& ours,
                       double& farthest_m, double& most_turned_rad) {
  farthest_m = 0;
  most_turned_rad = 0;
  for (int step = 0; step < 480; ++step) {
    const bool turn = (step / 60) % 2 == 1;
    bullet.Step(turn);
    ours.Step(turn);
    ASSERT_EQ(ours.body().getBasePos(), bullet.body().getBasePos()) << "step " << step;
    ASSERT_EQ(ours.body().getWorldToBaseRot(), bullet.body().getWorldToBaseRot()) << "step " << step;
    ASSERT_EQ(ours.body().getBaseVel(), bullet.body().getBaseVel()) << "step " << step;
    ASSERT_EQ(ours.body().getBaseOmega(), bullet.body().getBaseOmega()) << "step " << step;
    farthest_m = std::max(farthest_m, std::hypot(ours.body().getBasePos().x(), ours.body().getBasePos().y()));
    most_turned_rad = std::max(most_turned_rad, std::abs(ours.Yaw()));
  }
}

TEST(DriveConstraint, DrivesAsBulletsFixedConstraintBitForBit) {
  DrivenBody<btMultiBodyFixedConstraint> bullet;
  DrivenBody<DriveConstraint> ours;
  double farthest_m = 0;
  double most_turned_rad = 0;
  ExpectBulletsBits(bullet, ours, farthest_m, most_turned_rad);
  // And it drove: 1 mm a step in the straight stretches (6 cm in the first) and 3 degrees a step
  // in the turns (half a turn in each), as pybullet's robot is driven.
  EXPECT_GT(farthest_m, 0.055);
  EXPECT_GT(most_turned_rad, 3.0);
}

TEST(DriveConstraint, ABodyRigidMultiBodyResponseDoesNotCoverGetsBulletsRows) {
  // A body with a link that may sleep: Bullet's fillMultiBodyConstraint sets its rows up.
  DrivenBody<btMultiBodyFixedConstraint> bullet(/*can_sleep=*/true);
  DrivenBody<DriveConstraint> ours(/*can_sleep=*/true);
  double farthest_m = 0;
  double most_turned_rad = 0;
  ExpectBulletsBits(bullet, ours, farthest_m, most_turned_rad);
  EXPECT_GT(farthest_m, 0.055);
}

}  // namespace
}  // namespace sam::sim::physics
