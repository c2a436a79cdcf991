#include "server/sim/physics/rigid_multibody_response.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "tests/server/sim/physics/bullet_test_scene.h"

namespace sam::sim::physics {
namespace {

// A floor, a cube and a two-part body like the robot (its link heavier than the robot's blade,
// offset and turned, so its spatial inertia is not diagonal), tumbled for a while by Bullet's own
// solver so that the poses are no longer aligned with the world.
class TumbledBodies : public ::testing::Test {
 protected:
  explicit TumbledBodies(bool tumble = true) {
    floor_ = scene_.AddFloor();
    cube_ = scene_.AddBox(btVector3(0.022, 0.022, 0.022), 0.01, btVector3(0.3, 0, 0.05), 0.5);
    two_part_ = scene_.AddTwoPartBody(btVector3(0.05, 0.04, 0.02), 0.1, btVector3(0, 0, 0.08),
                                      btVector3(0.01, 0.04, 0.015), 0.05, btVector3(0.055, 0, 0.005),
                                      btQuaternion(btVector3(0.2, 0.1, 1).normalized(), 0.3), 0.5);
    if (tumble) {
      cube_->setBaseOmega(btVector3(3, -2, 5));
      two_part_->setBaseOmega(btVector3(1.5, -0.7, 4));
      two_part_->setBaseVel(btVector3(0.2, 0.1, 0));
    }
    // Upright, one step of free fall: Bullet has computed the inertia and (next to) nothing turned.
    for (int step = 0; step < (tumble ? 20 : 1); ++step) scene_.Step();
    // What the solver's setup sees: Bullet's cached rotations of the poses as they are now.
    scene_.world().forwardKinematics();
  }

  // Bullet's and ours for random rows at random points about `body`'s `link` (-1: its base).
  void ExpectBulletsBits(btMultiBody& body, int link) {
    const RigidMultiBodyResponse response(body);
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> coordinate(-0.1, 0.1);
    auto random_vector = [&] { return btVector3(coordinate(random), coordinate(random), coordinate(random)); };
    btAlignedObjectArray<btScalar> scratch_r;
    btAlignedObjectArray<btVector3> scratch_v;
    btAlignedObjectArray<btMatrix3x3> scratch_m;
    for (int row = 0; row < 200; ++row) {
      // Some rows as a room makes them (axis-aligned normals at the body's centre: zero entries,
      // whose signs must come out as Bullet's too), the rest anywhere.
      // Row 1 is all zeros: its response is zeros whose signs are all Bullet's arithmetic leaves.
      const bool aligned = row % 4 == 0;
      const btVector3 point = aligned ? body.getBasePos() : body.getBasePos() + random_vector();
      btVector3 normal_linear = aligned ? btVector3(0, 0, (row % 8 == 0) ? 1 : -1) : random_vector().normalized();
      btVector3 normal_angular = row % 3 == 0 ? btVector3(0, 0, 0) : random_vector();
      if (row == 1) normal_linear = normal_angular = btVector3(0, 0, 0);
      btScalar bullets_jacobian[6];
      btScalar jacobian[6];
      body.fillConstraintJacobianMultiDof(link, point, normal_angular, normal_linear, bullets_jacobian, scratch_r,
                                          scratch_v, scratch_m);
      response.FillJacobian(point, normal_angular, normal_linear, jacobian);
      ASSERT_EQ(std::memcmp(jacobian, bullets_jacobian, sizeof jacobian), 0) << "row " << row;
      btScalar bullets_response[6];
      btScalar ours[6];
      body.calcAccelerationDeltasMultiDof(jacobian, bullets_response, scratch_r, scratch_v);
      response.UnitResponse(jacobian, ours);
      for (int i = 0; i < 6; ++i) {
        ASSERT_EQ(std::memcmp(&ours[i], &bullets_response[i], sizeof ours[i]), 0)
            << "row " << row << " entry " << i << ": " << ours[i] << " against Bullet's " << bullets_response[i];
      }
    }
  }

  BulletTestScene<btMultiBodyConstraintSolver> scene_;
  btMultiBody* floor_ = nullptr;
  btMultiBody* cube_ = nullptr;
  btMultiBody* two_part_ = nullptr;
};

TEST_F(TumbledBodies, ACubesRowsAreBulletsBitForBit) { ExpectBulletsBits(*cube_, -1); }

TEST_F(TumbledBodies, TheFloorsRowsAreBulletsBitForBit) { ExpectBulletsBits(*floor_, -1); }

TEST_F(TumbledBodies, ATwoPartBodysRowsAreBulletsBitForBitAtItsBaseAndItsLink) {
  ExpectBulletsBits(*two_part_, -1);
  ExpectBulletsBits(*two_part_, 0);
}

// The same bodies as they were placed, aligned with the world, whose rows have more zero entries.
class UprightBodies : public TumbledBodies {
 protected:
  UprightBodies() : TumbledBodies(false) {}
};

TEST_F(UprightBodies, ATwoPartBodysRowsAreBulletsBitForBitAtItsBaseAndItsLink) {
  ExpectBulletsBits(*two_part_, -1);
  ExpectBulletsBits(*two_part_, 0);
}

TEST_F(UprightBodies, ACubesRowsAreBulletsBitForBit) { ExpectBulletsBits(*cube_, -1); }

TEST_F(UprightBodies, AreUpright) {
  EXPECT_LT(two_part_->getWorldToBaseRot().angleShortestPath(btQuaternion::getIdentity()), 1e-9);
  EXPECT_EQ(cube_->getWorldToBaseRot().angleShortestPath(btQuaternion::getIdentity()), 0);
}

TEST_F(TumbledBodies, TheScenesPosesAreNoLongerAligned) {
  // Otherwise the rotations above would be identities and prove little.
  EXPECT_GT(std::abs(cube_->getWorldToBaseRot().getAngle()), 0.1);
  EXPECT_GT(std::abs(two_part_->getWorldToBaseRot().getAngle()), 0.1);
  EXPECT_GT(std::abs(two_part_->getWorldToBaseRot().getAxis().x()), 0.01);
}

TEST_F(TumbledBodies, AHeavierBodyRespondsLess) {
  const RigidMultiBodyResponse cube(*cube_);
  const RigidMultiBodyResponse two_part(*two_part_);
  const btScalar push_x[6] = {0, 0, 0, 1, 0, 0};
  btScalar cube_response[6];
  btScalar two_part_response[6];
  cube.UnitResponse(push_x, cube_response);
  two_part.UnitResponse(push_x, two_part_response);
  // A unit impulse along x through the centre: 1 / mass along x.
  EXPECT_NEAR(cube_response[3], 1 / 0.01, 1e-9);
  EXPECT_NEAR(two_part_response[3], 1 / 0.15, 0.2);
  const RigidMultiBodyResponse floor(*floor_);
  btScalar floor_response[6];
  floor.UnitResponse(push_x, floor_response);
  for (btScalar value : floor_response) EXPECT_EQ(value, 0);
}

TEST(RigidMultiBodyResponse, CoversBodiesWithoutDofsOnly) {
  BulletTestScene<btMultiBodyConstraintSolver> scene;
  const btVector3 half(0.05, 0.05, 0.05);
  EXPECT_TRUE(RigidMultiBodyResponse::Covers(*scene.AddBox(half, 0, btVector3(0, 0, 0), 1)));
  EXPECT_TRUE(RigidMultiBodyResponse::Covers(*scene.AddBox(half, 1, btVector3(1, 0, 0), 1)));
  EXPECT_TRUE(
      RigidMultiBodyResponse::Covers(*scene.AddTwoPartBody(half, 1, btVector3(2, 0, 0), half, 1, btVector3(0.1, 0, 0),
                                                           btQuaternion::getIdentity(), 1)));
  // A body with links that may sleep: Bullet would solve it with whatever inertia it last computed.
  EXPECT_FALSE(
      RigidMultiBodyResponse::Covers(*scene.AddTwoPartBody(half, 1, btVector3(3, 0, 0), half, 1, btVector3(0.1, 0, 0),
                                                           btQuaternion::getIdentity(), 1, true)));
  // A joint that moves.
  btMultiBody hinged(1, 1, btVector3(1, 1, 1), false, false);
  hinged.setupRevolute(0, 1, btVector3(1, 1, 1), -1, btQuaternion::getIdentity(), btVector3(0, 0, 1),
                       btVector3(0.1, 0, 0), btVector3(0.1, 0, 0));
  hinged.finalizeMultiDof();
  EXPECT_FALSE(RigidMultiBodyResponse::Covers(hinged));
}

}  // namespace
}  // namespace sam::sim::physics
