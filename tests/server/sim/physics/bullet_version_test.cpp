// The Bullet the physics extensions were written against (docs/BULLET.md): 3.24 in double
// precision, whose multibody solver keeps each multibody's own velocity change up to date with
// the solver's copy during its iterations (MultiBodyRowSolver does the same, and defers it).
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <LinearMath/btScalar.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "tests/server/sim/physics/bullet_test_scene.h"

namespace sam::sim::physics {
namespace {

TEST(Bullet, IsVersion324InDoublePrecision) {
  EXPECT_EQ(btGetVersion(), 324) << "the physics extensions mirror Bullet 3.24's solver: docs/BULLET.md, upgrading";
  EXPECT_TRUE(btIsDoublePrecision());
  EXPECT_EQ(sizeof(btScalar), sizeof(double));
}

// Bullet's own solver, stopped after its iterations: each multibody's own velocity change
// against the solver's copy of it.
class IterationsProbe final : public btMultiBodyConstraintSolver {
 public:
  int bodies_compared = 0;
  int bodies_equal = 0;
  bool some_change = false;

 protected:
  btScalar solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int num_bodies,
                                             btPersistentManifold** manifolds, int num_manifolds,
                                             btTypedConstraint** constraints, int num_constraints,
                                             const btContactSolverInfo& info, btIDebugDraw* debug) override {
    const btScalar residual =
        btMultiBodyConstraintSolver::solveGroupCacheFriendlyIterations(bodies, num_bodies, manifolds, num_manifolds,
                                                                       constraints, num_constraints, info, debug);
    std::vector<const btMultiBody*> seen;
    for (int j = 0; j < m_multiBodyNormalContactConstraints.size(); ++j) {
      const btMultiBodySolverConstraint& row = m_multiBodyNormalContactConstraints[j];
      for (const btMultiBody* body : {row.m_multiBodyA, row.m_multiBodyB}) {
        if (body == nullptr || body->hasFixedBase() || std::find(seen.begin(), seen.end(), body) != seen.end()) {
          continue;
        }
        seen.push_back(body);
        const int coordinates = body->getNumDofs() + 6;
        const btScalar* solvers = &m_data.m_deltaVelocities[body->getCompanionId()];
        const btScalar* own = body->getDeltaVelocityVector();
        ++bodies_compared;
        if (std::memcmp(solvers, own, coordinates * sizeof(btScalar)) == 0) ++bodies_equal;
        for (int i = 0; i < coordinates; ++i) some_change = some_change || solvers[i] != 0;
      }
    }
    return residual;
  }
};

TEST(Bullet, ItsSolverKeepsTheBodiesVelocityChangesUpToDateDuringItsIterations) {
#ifndef DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS
  FAIL() << "btMultiBodyConstraintSolver.h does not define DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS";
#endif
  // And the shared library was built so: a cube sliding on the floor, its contact rows resolved by
  // Bullet's iterations, has its own velocity change equal to the solver's after them.
  BulletTestScene<IterationsProbe> scene;
  scene.AddFloor();
  btMultiBody* cube = scene.AddBox(btVector3(0.022, 0.022, 0.022), 0.01, btVector3(0, 0, 0.022), 0.5);
  cube->setBaseVel(btVector3(0.5, 0.2, 0));
  for (int step = 0; step < 10; ++step) scene.Step();
  EXPECT_GT(scene.solver().bodies_compared, 5);
  EXPECT_EQ(scene.solver().bodies_equal, scene.solver().bodies_compared);
  EXPECT_TRUE(scene.solver().some_change) << "the contact rows moved the cube";
}

}  // namespace
}  // namespace sam::sim::physics
