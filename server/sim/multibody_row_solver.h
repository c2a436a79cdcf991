// Bullet's btMultiBodyConstraintSolver with its iterations (solveSingleIteration) and its contact
// rows' setup (convertContacts) rewritten for speed, measured on the same scenes
// (docs/BENCHMARKS.md): first 11% less CPU an action in every room, then 8%, then 11–12% more.
// - Row by row in Bullet 3.24's order, with its arithmetic in its order, but compiled here where
//   the row functions inline: Debian's shared library calls them, and applyDeltaVee, out of line
//   for every row. With ConeClip::kBulletsTrigonometry that alone is Bullet's solver bit for bit
//   (every golden hash held) and saves 4%.
// - A sliding contact's two friction rows are clipped to the friction cone (pybullet's implicit
//   cone friction) by sum / magnitude where Bullet takes sin and cos of atan2 of the same sums:
//   the same projection, rounded differently (1e-16 relative), without three libm calls per row
//   pair and iteration (8-10% of a SmallEmpty step in perf). That is what the world uses.
// - Work whose result is known leaves the same bits: a friction pair that neither presses nor
//   holds impulse is skipped, and so is a row's end at a fixed base (floor, walls, columns), whose
//   velocity change is +0 and which an impulse does not move (9120f07, c7e5546: 8% less CPU).
// - A multibody's own velocity change (Bullet keeps it up to date with the solver's copy after
//   every impulse) is set once from the solver's copy after the last iteration: nothing reads it
//   in between, and both are the same sums of the same terms from +0.
// - The contact rows are set up as Bullet sets them up (convertMultiBodyContact), in the same order
//   and arithmetic, for manifolds between multibodies whose joints are all fixed (every body of a
//   room) and the solver settings a room uses; their Jacobians and unit responses come from
//   RigidMultiBodyResponse, which computes each body's inverse inertia once instead of for every
//   row. Bullet sets up any other manifold itself; the joint and drive rows are each constraint's
//   own (createConstraintRows; the robot's drive is a DriveConstraint).
// Bullet warm-starts and writes back as before.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <deque>
#include <vector>

#include "server/sim/rigid_multibody_response.h"

namespace sam::sim {

class MultiBodyRowSolver final : public btMultiBodyConstraintSolver {
 public:
  enum class ConeClip {
    kQuotients,            // sum / magnitude: what the world uses
    kBulletsTrigonometry,  // sin and cos of atan2, as Bullet: Bullet's solver bit for bit (tests)
  };
  enum class ContactSetup {
    kRigidMultiBodies,  // RigidMultiBodyResponse where it covers a manifold: what the world uses
    kBullets,           // convertMultiBodyContact for every manifold (tests)
  };
  explicit MultiBodyRowSolver(ConeClip cone_clip = ConeClip::kQuotients,
                              ContactSetup contact_setup = ContactSetup::kRigidMultiBodies)
      : cone_clip_(cone_clip), contact_setup_(contact_setup) {}

  // Manifolds set up by each path since construction (tests and benchmarks).
  long long rigid_manifolds_set_up() const { return rigid_manifolds_set_up_; }
  long long bullet_manifolds_set_up() const { return bullet_manifolds_set_up_; }
  // Island solves whose bodies' own velocity changes were set after the iterations.
  long long solves_with_body_velocity_changes_deferred() const { return deferred_solves_; }

 protected:
  void convertContacts(btPersistentManifold** manifolds, int num_manifolds, const btContactSolverInfo& info) override;

  btScalar solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int num_bodies,
                                             btPersistentManifold** manifolds, int num_manifolds,
                                             btTypedConstraint** constraints, int num_constraints,
                                             const btContactSolverInfo& info, btIDebugDraw* debug) override;

  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds, btTypedConstraint** constraints,
                                int num_constraints, const btContactSolverInfo& info, btIDebugDraw* debug) override;

 private:
  struct RowSide;
  static RowSide SideA(const btMultiBodySolverConstraint& row);
  static RowSide SideB(const btMultiBodySolverConstraint& row);
  // The change of the row's relative velocity that the impulses so far have made at one end.
  btScalar VelocityChange(const RowSide& side);
  void ApplyImpulse(const RowSide& side, btScalar impulse);
  void ApplyImpulse(const btMultiBodySolverConstraint& row, btScalar impulse);
  // The unclamped impulse sum of a row after this iteration's correction; `delta` its change.
  btScalar UnclampedSum(const btMultiBodySolverConstraint& row, btScalar& delta);
  // One row clamped to its limits; returns the row's velocity error, as Bullet's residual.
  btScalar ResolveRow(const btMultiBodySolverConstraint& row);
  // A contact's two friction rows clamped together to the friction cone.
  btScalar ResolveFrictionPair(const btMultiBodySolverConstraint& first, const btMultiBodySolverConstraint& second);
  static void MarkVelocitiesChanged(const btMultiBodySolverConstraint& row);
  // The multibodies at the ends of this island's rows, each once.
  void CollectRowBodies();

  // Contact setup (multibody_contact_rows.cpp).
  struct ManifoldEnds;
  // The response of `body` for this island's setup (made when first asked); null if not covered.
  const RigidMultiBodyResponse* ResponseOf(btMultiBody& body);
  bool CoversManifold(const btPersistentManifold& manifold, const btContactSolverInfo& info);
  void ConvertRigidContact(btPersistentManifold& manifold, const btContactSolverInfo& info);
  btMultiBodySolverConstraint& NewContactRow(btMultiBodyConstraintArray& rows, const ManifoldEnds& ends,
                                             btManifoldPoint& point);
  void SetUpContactRow(btMultiBodySolverConstraint& row, const ManifoldEnds& ends, const btVector3& normal,
                       btManifoldPoint& point, const btContactSolverInfo& info, btScalar& relaxation, bool is_friction);

  ConeClip cone_clip_;
  ContactSetup contact_setup_;
  // While set, an impulse changes the solver's copy of a multibody's velocity change only; the
  // body's own is set from it after the last iteration (solveGroupCacheFriendlyIterations).
  bool defer_body_velocity_changes_ = false;
  std::vector<btMultiBody*> row_bodies_;
  std::vector<char> body_collected_;  // by velocity index
  // The bodies of the island being set up, in the order first met (a deque: rows keep references).
  std::deque<RigidMultiBodyResponse> responses_;
  long long rigid_manifolds_set_up_ = 0;
  long long bullet_manifolds_set_up_ = 0;
  long long deferred_solves_ = 0;
};

}  // namespace sam::sim
