#include "server/sim/multibody_row_solver.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

namespace sam::sim {
namespace {

constexpr double kTimeStep_s = 1.0 / 240;
constexpr double kGravity_mps2 = 9.8;
constexpr double kCubeHalfWidth_m = 0.022;
constexpr double kCubeMass_kg = 0.01;

// A floor (friction 1), a cube sliding freely (friction 0.5) and a cube dragged across the floor
// by a force-limited fixed constraint re-aimed 5 mm ahead every step, as the robot is driven:
// contact rows, cone-clipped friction pairs and joint rows, with `Solver` solving them.
template <typename Solver>
class SlidingCubes {
 public:
  template <typename... SolverArgs>
  explicit SlidingCubes(double initial_speed_mps, SolverArgs... solver_args) : solver_(solver_args...) {
    world_.setGravity(btVector3(0, 0, -kGravity_mps2));
    world_.getSolverInfo().m_numIterations = 50;
    world_.getSolverInfo().m_leastSquaresResidualThreshold = 1e-7;
    AddBody(new btBoxShape(btVector3(2, 2, 0.5)), 0, btVector3(0, 0, -0.5), 1.0);
    free_cube_ = AddBody(new btBoxShape(btVector3(kCubeHalfWidth_m, kCubeHalfWidth_m, kCubeHalfWidth_m)), kCubeMass_kg,
                         btVector3(0, 0, kCubeHalfWidth_m), 0.5);
    free_cube_->setBaseVel(btVector3(initial_speed_mps, 0.3 * initial_speed_mps, 0));
    free_cube_->setBaseOmega(btVector3(0, 0, 2));
    dragged_cube_ = AddBody(new btBoxShape(btVector3(kCubeHalfWidth_m, kCubeHalfWidth_m, kCubeHalfWidth_m)),
                            kCubeMass_kg, btVector3(0, 0.5, kCubeHalfWidth_m), 0.5);
    btMatrix3x3 identity;
    identity.setIdentity();
    drag_ = std::make_unique<btMultiBodyFixedConstraint>(dragged_cube_, -1, static_cast<btRigidBody*>(nullptr),
                                                         btVector3(0, 0, 0), btVector3(0, 0.5, kCubeHalfWidth_m),
                                                         identity, identity);
    drag_->setMaxAppliedImpulse(0.2 * kTimeStep_s);
    world_.addMultiBodyConstraint(drag_.get());
  }

  ~SlidingCubes() {
    world_.removeMultiBodyConstraint(drag_.get());
    for (auto& collider : colliders_) world_.removeCollisionObject(collider.get());
    for (auto& body : bodies_) world_.removeMultiBody(body.get());
  }

  void Step() {
    const btVector3 dragged = dragged_cube_->getBasePos();
    drag_->setPivotInB(btVector3(dragged.x() + 0.005, dragged.y(), kCubeHalfWidth_m));
    world_.stepSimulation(kTimeStep_s, 0);
  }

  const btMultiBody& free_cube() const { return *free_cube_; }
  const btMultiBody& dragged_cube() const { return *dragged_cube_; }

 private:
  btMultiBody* AddBody(btCollisionShape* shape, double mass_kg, const btVector3& position, double friction) {
    shapes_.emplace_back(shape);
    btVector3 inertia(0, 0, 0);
    if (mass_kg > 0) shape->calculateLocalInertia(mass_kg, inertia);
    auto body = std::make_unique<btMultiBody>(0, mass_kg, inertia, mass_kg == 0, false);
    btTransform transform;
    transform.setIdentity();
    transform.setOrigin(position);
    body->setBaseWorldTransform(transform);
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body.get(), -1);
    collider->setCollisionShape(shape);
    collider->setWorldTransform(transform);
    collider->setFriction(friction);
    if (mass_kg == 0) {
      collider->setCollisionFlags(collider->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
      world_.addCollisionObject(collider.get(), btBroadphaseProxy::StaticFilter,
                                btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    } else {
      world_.addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    }
    body->setBaseCollider(collider.get());
    body->finalizeMultiDof();
    world_.addMultiBody(body.get());
    colliders_.push_back(std::move(collider));
    bodies_.push_back(std::move(body));
    return bodies_.back().get();
  }

  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_{&configuration_};
  btDbvtBroadphase broadphase_;
  Solver solver_;
  btMultiBodyDynamicsWorld world_{&dispatcher_, &broadphase_, &solver_, &configuration_};
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBody>> bodies_;
  btMultiBody* free_cube_ = nullptr;
  btMultiBody* dragged_cube_ = nullptr;
  std::unique_ptr<btMultiBodyFixedConstraint> drag_;
};

TEST(MultiBodyRowSolver, TheWorldUsesTwoFrictionDirectionsWithTheImplicitCone) {
  // The rows this solver rewrites are the ones Bullet's default solver mode asks for.
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher(&configuration);
  btDbvtBroadphase broadphase;
  MultiBodyRowSolver solver;
  btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration);
  const int mode = world.getSolverInfo().m_solverMode;
  EXPECT_NE(mode & SOLVER_USE_2_FRICTION_DIRECTIONS, 0);
  EXPECT_EQ(mode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION, 0);
}

TEST(MultiBodyRowSolver, WithBulletsTrigonometryItIsBulletsSolverBitForBit) {
  SlidingCubes<btMultiBodyConstraintSolver> bullet(1.0);
  SlidingCubes<MultiBodyRowSolver> ours(1.0, MultiBodyRowSolver::ConeClip::kBulletsTrigonometry);
  for (int step = 0; step < 240; ++step) {
    bullet.Step();
    ours.Step();
    ASSERT_EQ(ours.free_cube().getBasePos(), bullet.free_cube().getBasePos()) << "step " << step;
    ASSERT_EQ(ours.free_cube().getBaseVel(), bullet.free_cube().getBaseVel()) << "step " << step;
    ASSERT_EQ(ours.free_cube().getBaseOmega(), bullet.free_cube().getBaseOmega()) << "step " << step;
    ASSERT_EQ(ours.dragged_cube().getBasePos(), bullet.dragged_cube().getBasePos()) << "step " << step;
  }
}

TEST(MultiBodyRowSolver, FollowsBulletsSolverToARounding) {
  SlidingCubes<btMultiBodyConstraintSolver> bullet(1.0);
  SlidingCubes<MultiBodyRowSolver> ours(1.0);
  auto position_difference_m = [&] {
    return std::max((ours.free_cube().getBasePos() - bullet.free_cube().getBasePos()).length(),
                    (ours.dragged_cube().getBasePos() - bullet.dragged_cube().getBasePos()).length());
  };
  auto velocity_difference_mps = [&] {
    return std::max((ours.free_cube().getBaseVel() - bullet.free_cube().getBaseVel()).length(),
                    (ours.dragged_cube().getBaseVel() - bullet.dragged_cube().getBaseVel()).length());
  };
  // The only difference is the rounding of the friction cone's sine and cosine (1e-16 relative):
  // step by step the two agree to that, until a contact point that one of them keeps and the
  // other drops makes it a bounce of the free cube that differs (measured: 4e-5 m after 1 s).
  for (int step = 0; step < 20; ++step) {
    bullet.Step();
    ours.Step();
    ASSERT_LT(position_difference_m(), 1e-12) << "step " << step;
    ASSERT_LT(velocity_difference_mps(), 1e-12) << "step " << step;
  }
  for (int step = 20; step < 240; ++step) {
    bullet.Step();
    ours.Step();
  }
  EXPECT_LT(position_difference_m(), 1e-4);
  // And the scene did what it was built to do: both cubes slid across the floor.
  EXPECT_GT(ours.free_cube().getBasePos().x(), 0.05);
  EXPECT_GT(ours.dragged_cube().getBasePos().x(), 0.05);
  EXPECT_NEAR(ours.free_cube().getBasePos().z(), kCubeHalfWidth_m, 1e-3);
}

TEST(MultiBodyRowSolver, ASlidingCubeSlowsAtTheFrictionConesLimit) {
  // Friction 0.5 on a floor of friction 1: Bullet combines them to 0.5, so a sliding cube slows
  // by 0.5 g whatever its direction, if the pair of friction rows is clipped to the cone.
  SlidingCubes<MultiBodyRowSolver> world(1.0);
  for (int step = 0; step < 5; ++step) world.Step();  // settle the contact manifold
  const btVector3 before = world.free_cube().getBaseVel();
  constexpr int kSteps = 24;
  for (int step = 0; step < kSteps; ++step) world.Step();
  const btVector3 after = world.free_cube().getBaseVel();
  const double deceleration_mps2 = (before.length() - after.length()) / (kSteps * kTimeStep_s);
  EXPECT_NEAR(deceleration_mps2, 0.5 * kGravity_mps2, 0.1 * 0.5 * kGravity_mps2);
  // The cone slows it along its own direction of travel.
  EXPECT_NEAR(after.normalized().dot(before.normalized()), 1.0, 1e-3);
}

}  // namespace
}  // namespace sam::sim
