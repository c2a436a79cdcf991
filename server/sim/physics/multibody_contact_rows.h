// The contact rows of a manifold between two multibodies whose joints are all fixed (every body of
// a room), set up as Bullet 3.24's btMultiBodyConstraintSolver sets them up (convertMultiBodyContact,
// setupMultiBodyContactConstraint, addMultiBodyFrictionConstraint): the same rows in the same order
// with the same arithmetic, under the solver settings a room uses (no articulated warm-starting, no
// cached friction directions, no rolling, spinning or anisotropic friction). Each row end's Jacobian
// and unit response come from RigidMultiBodyResponse, which works out each body's inverse inertia
// once for the island instead of once for every row. Covers says which manifolds; Bullet sets up
// the others.
#pragma once

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/ConstraintSolver/btContactSolverInfo.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodySolverConstraint.h>

#include <deque>

#include "server/sim/physics/rigid_multibody_response.h"

namespace sam::sim::physics {

class MultiBodyContactRows {
 public:
  // Rows go where the solver keeps them: its Jacobian data, its normal and its friction rows.
  MultiBodyContactRows(btMultiBodyJacobianData& data, btMultiBodyConstraintArray& normal_rows,
                       btMultiBodyConstraintArray& friction_rows)
      : data_(data), normal_rows_(normal_rows), friction_rows_(friction_rows) {}

  // Forgets the bodies of the last island's setup (their poses have moved since).
  void StartIsland() { responses_.clear(); }

  // Whether SetUp gives `manifold` Bullet's rows under `info`: both ends multibodies that
  // RigidMultiBodyResponse covers, without anisotropic, rolling or spinning friction, and settings
  // without articulated warm-starting or cached friction directions.
  bool Covers(const btPersistentManifold& manifold, const btContactSolverInfo& info);

  // Appends the rows of `manifold`'s points: for each, a normal row and its one or two friction
  // rows. Requires Covers(manifold, info).
  void SetUp(btPersistentManifold& manifold, const btContactSolverInfo& info);

 private:
  struct ManifoldEnds {
    const RigidMultiBodyResponse* a;
    int link_a;
    const RigidMultiBodyResponse* b;
    int link_b;
  };
  // The response of `body` for this island (made when first asked); null if not covered.
  const RigidMultiBodyResponse* ResponseOf(btMultiBody& body);
  static btMultiBodySolverConstraint& NewRow(btMultiBodyConstraintArray& rows, const ManifoldEnds& ends,
                                             btManifoldPoint& point);
  // setupMultiBodyContactConstraint with its defaults (no desired velocity, no slip).
  void SetUpRow(btMultiBodySolverConstraint& row, const ManifoldEnds& ends, const btVector3& normal,
                btManifoldPoint& point, const btContactSolverInfo& info, btScalar& relaxation, bool is_friction);

  btMultiBodyJacobianData& data_;
  btMultiBodyConstraintArray& normal_rows_;
  btMultiBodyConstraintArray& friction_rows_;
  // The bodies of the island being set up, in the order first met (a deque: rows keep pointers).
  std::deque<RigidMultiBodyResponse> responses_;
};

}  // namespace sam::sim::physics
