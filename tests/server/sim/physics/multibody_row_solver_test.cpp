#include "server/sim/physics/multibody_row_solver.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "tests/server/sim/physics/bullet_test_scene.h"

namespace sam::sim::physics {
namespace {

constexpr double kTimeStep_s = kTestTimeStep_s;
constexpr double kGravity_mps2 = kTestGravity_mps2;
constexpr double kCubeHalfWidth_m = 0.022;
constexpr double kCubeMass_kg = 0.01;
const btVector3 kCubeHalfExtents_m(kCubeHalfWidth_m, kCubeHalfWidth_m, kCubeHalfWidth_m);

btMatrix3x3 Identity() {
  btMatrix3x3 identity;
  identity.setIdentity();
  return identity;
}

// A floor (friction 1), a cube sliding freely (friction 0.5) and a cube dragged across the floor
// by a force-limited fixed constraint re-aimed 5 mm ahead every step, as the robot is driven:
// contact rows, cone-clipped friction pairs and joint rows, with `Solver` solving them.
template <typename Solver>
class SlidingCubes {
 public:
  template <typename... SolverArgs>
  explicit SlidingCubes(double initial_speed_mps, SolverArgs... solver_args) : scene_(solver_args...) {
    scene_.AddFloor();
    free_cube_ = scene_.AddBox(kCubeHalfExtents_m, kCubeMass_kg, btVector3(0, 0, kCubeHalfWidth_m), 0.5);
    free_cube_->setBaseVel(btVector3(initial_speed_mps, 0.3 * initial_speed_mps, 0));
    free_cube_->setBaseOmega(btVector3(0, 0, 2));
    dragged_cube_ = scene_.AddBox(kCubeHalfExtents_m, kCubeMass_kg, btVector3(0, 0.5, kCubeHalfWidth_m), 0.5);
    drag_ = std::make_unique<btMultiBodyFixedConstraint>(dragged_cube_, -1, static_cast<btRigidBody*>(nullptr),
                                                         btVector3(0, 0, 0), btVector3(0, 0.5, kCubeHalfWidth_m),
                                                         Identity(), Identity());
    drag_->setMaxAppliedImpulse(0.2 * kTimeStep_s);
    scene_.AddConstraint(drag_.get());
  }

  void Step() {
    const btVector3 dragged = dragged_cube_->getBasePos();
    drag_->setPivotInB(btVector3(dragged.x() + 0.005, dragged.y(), kCubeHalfWidth_m));
    scene_.Step();
  }

  const btMultiBody& free_cube() const { return *free_cube_; }
  const btMultiBody& dragged_cube() const { return *dragged_cube_; }
  Solver& solver() { return scene_.solver(); }

 private:
  std::unique_ptr<btMultiBodyFixedConstraint> drag_;
  BulletTestScene<Solver> scene_;
  btMultiBody* free_cube_ = nullptr;
  btMultiBody* dragged_cube_ = nullptr;
};

// A two-part body like the robot (a base and a heavier link on a fixed joint, offset and turned,
// so that its spatial inertia is not diagonal) driven into a row of cubes by a force-limited fixed
// constraint re-aimed ahead every step, as the robot is driven.
template <typename Solver>
class PushedCubes {
 public:
  template <typename... SolverArgs>
  explicit PushedCubes(double cube_rolling_friction, int extra_solver_mode, SolverArgs... solver_args)
      : scene_(solver_args...) {
    scene_.world().getSolverInfo().m_solverMode |= extra_solver_mode;
    scene_.AddFloor();
    pusher_ =
        scene_.AddTwoPartBody(btVector3(0.05, 0.04, 0.02), 0.1, btVector3(0, 0, 0.0205), btVector3(0.01, 0.04, 0.015),
                              0.05, btVector3(0.055, 0, 0.005), btQuaternion(btVector3(0, 0, 1), 0.3), 0.5);
    for (int i = 0; i < 3; ++i) {
      btMultiBody* cube = scene_.AddBox(kCubeHalfExtents_m, kCubeMass_kg,
                                        btVector3(0.12 + 0.05 * i, 0.03 * (i - 1), kCubeHalfWidth_m), 0.5);
      cube->getBaseCollider()->setRollingFriction(cube_rolling_friction);
      cubes_.push_back(cube);
    }
    drive_ =
        std::make_unique<btMultiBodyFixedConstraint>(pusher_, -1, static_cast<btRigidBody*>(nullptr),
                                                     btVector3(0, 0, 0), pusher_->getBasePos(), Identity(), Identity());
    drive_->setMaxAppliedImpulse(10 * kTimeStep_s);
    scene_.AddConstraint(drive_.get());
  }

  void Step() {
    const btVector3 position = pusher_->getBasePos();
    drive_->setPivotInB(btVector3(position.x() + 0.005, position.y(), position.z()));
    scene_.Step();
  }

  const btMultiBody& pusher() const { return *pusher_; }
  const std::vector<btMultiBody*>& cubes() const { return cubes_; }
  Solver& solver() { return scene_.solver(); }

 private:
  std::unique_ptr<btMultiBodyFixedConstraint> drive_;
  BulletTestScene<Solver> scene_;
  btMultiBody* pusher_ = nullptr;
  std::vector<btMultiBody*> cubes_;
};

// Ours, with Bullet's trigonometry and our contact setup, pushing as Bullet's solver pushes:
// asserts the same bits on every step and returns ours at the end.
std::unique_ptr<PushedCubes<MultiBodyRowSolver>> PushAsBullet(double cube_rolling_friction, int extra_solver_mode = 0) {
  PushedCubes<btMultiBodyConstraintSolver> bullet(cube_rolling_friction, extra_solver_mode);
  auto ours = std::make_unique<PushedCubes<MultiBodyRowSolver>>(cube_rolling_friction, extra_solver_mode,
                                                                MultiBodyRowSolver::ConeClip::kAtan2,
                                                                MultiBodyRowSolver::ContactSetup::kRigidResponse);
  auto same = [](const btMultiBody& a, const btMultiBody& b) {
    return a.getBasePos() == b.getBasePos() && a.getBaseVel() == b.getBaseVel() &&
           a.getBaseOmega() == b.getBaseOmega() && a.getWorldToBaseRot() == b.getWorldToBaseRot();
  };
  for (int step = 0; step < 240; ++step) {
    bullet.Step();
    ours->Step();
    EXPECT_TRUE(same(ours->pusher(), bullet.pusher())) << "the pusher, step " << step;
    for (size_t i = 0; i < ours->cubes().size(); ++i) {
      EXPECT_TRUE(same(*ours->cubes()[i], *bullet.cubes()[i])) << "cube " << i << ", step " << step;
    }
    if (::testing::Test::HasFailure()) break;
  }
  // The pusher did push the cubes.
  EXPECT_GT(ours->pusher().getBasePos().x(), 0.1);
  EXPECT_GT(ours->cubes()[0]->getBasePos().x(), 0.15);
  return ours;
}

TEST(MultiBodyRowSolver, ItsContactSetupIsBulletsBitForBitForABodyWithAFixedLink) {
  const auto ours = PushAsBullet(0.0);
  // Every manifold went through our setup, and every solve left the bodies' own velocity changes
  // to the end of its iterations (one solve a step: Bullet batches this scene's islands into one).
  EXPECT_GT(ours->solver().rigid_manifolds_set_up(), 240);
  EXPECT_EQ(ours->solver().bullet_manifolds_set_up(), 0);
  EXPECT_EQ(ours->solver().solves_with_body_velocity_changes_deferred(), 240);
}

TEST(MultiBodyRowSolver, AfterAWarmStartTheBodiesVelocityChangesAreKeptAsBulletKeepsThem) {
  // Articulated warm-starting applies last step's impulses in the setup, to the bodies' own
  // velocity changes too: those solves keep them up to date impulse by impulse, as Bullet does.
  // (The contact setup is then Bullet's as well.)
  const auto ours = PushAsBullet(0.0, SOLVER_USE_ARTICULATED_WARMSTARTING);
  EXPECT_EQ(ours->solver().rigid_manifolds_set_up(), 0);
  EXPECT_LT(ours->solver().solves_with_body_velocity_changes_deferred(), 10);
}

TEST(MultiBodyRowSolver, AManifoldItDoesNotCoverIsSetUpByBullet) {
  // Rolling friction adds torsional rows, which only Bullet's setup makes: the cubes' manifolds
  // go to Bullet, the pusher's with the floor to ours, and the bits are Bullet's throughout.
  const auto ours = PushAsBullet(0.001);
  EXPECT_GT(ours->solver().rigid_manifolds_set_up(), 240);
  EXPECT_GT(ours->solver().bullet_manifolds_set_up(), 240);
}

TEST(MultiBodyRowSolver, WithBulletsContactSetupEveryManifoldGoesToBullet) {
  PushedCubes<MultiBodyRowSolver> ours(0.0, 0, MultiBodyRowSolver::ConeClip::kAtan2,
                                       MultiBodyRowSolver::ContactSetup::kBullet);
  for (int step = 0; step < 10; ++step) ours.Step();
  EXPECT_EQ(ours.solver().rigid_manifolds_set_up(), 0);
  EXPECT_GT(ours.solver().bullet_manifolds_set_up(), 10);
}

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
  SlidingCubes<MultiBodyRowSolver> ours(1.0, MultiBodyRowSolver::ConeClip::kAtan2);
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
}  // namespace sam::sim::physics
