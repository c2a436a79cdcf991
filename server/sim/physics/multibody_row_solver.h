// Bullet 3.24's btMultiBodyConstraintSolver with its iterations and its contact rows' setup done
// here, where they inline, on the same rows in the same order:
// - solveSingleIteration resolves Bullet's rows (resolveSingleConstraintRowGeneric,
//   resolveConeFrictionConstraintRows) with Bullet's arithmetic in its order. A sliding contact's
//   two friction rows are clipped to the friction cone (pybullet's implicit cone friction) by
//   sum / magnitude (ConeClip::kSumOverMagnitude, what the world uses); Bullet takes sin and cos of
//   atan2 of the same sums (ConeClip::kAtan2), the same projection rounded differently (1e-16
//   relative). With kAtan2 the solver is Bullet's bit for bit.
// - Work whose result is known is left out, leaving the same bits: a friction pair that neither
//   presses nor holds impulse, and a row's end at a fixed base (floor, walls, columns), whose
//   velocity change is +0 and which an impulse does not move.
// - A multibody's own velocity change, which Bullet keeps up to date with the solver's copy after
//   every impulse (DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS), is set once from the
//   solver's copy after the last iteration: nothing reads it in between, and both are the same sums
//   of the same terms from +0. A solve whose bodies' changes did not start at +0 keeps Bullet's way.
// - convertContacts sets up the contact rows of the manifolds MultiBodyContactRows covers
//   (ContactSetup::kRigidResponse) and leaves the others to Bullet's convertMultiBodyContact;
//   ContactSetup::kBullet leaves every manifold to Bullet. The joint and drive rows are each
//   constraint's own (createConstraintRows; the robot's drive is a DriveConstraint).
// Bullet's setup, warm start and write-back run as they are. docs/BULLET.md lists the Bullet
// functions this mirrors; docs/BENCHMARKS.md what each part saves.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <vector>

#include "server/sim/physics/multibody_contact_rows.h"

namespace sam::sim::physics {

class MultiBodyRowSolver final : public btMultiBodyConstraintSolver {
 public:
  // How a sliding contact's two friction rows are scaled back onto the friction cone.
  enum class ConeClip {
    kSumOverMagnitude,  // each row's sum over the pair's magnitude: what the world uses
    kAtan2,             // sin and cos of atan2 of the sums, as Bullet: Bullet's solver bit for bit
  };
  // Who sets up the contact rows of a manifold that MultiBodyContactRows covers.
  enum class ContactSetup {
    kRigidResponse,  // MultiBodyContactRows (the same bits, less work): what the world uses
    kBullet,         // Bullet's convertMultiBodyContact, as for every other manifold
  };
  explicit MultiBodyRowSolver(ConeClip cone_clip = ConeClip::kSumOverMagnitude,
                              ContactSetup contact_setup = ContactSetup::kRigidResponse)
      : cone_clip_(cone_clip),
        contact_setup_(contact_setup),
        contact_rows_(m_data, m_multiBodyNormalContactConstraints, m_multiBodyFrictionContactConstraints) {}
  // contact_rows_ refers to this solver's own rows.
  MultiBodyRowSolver(const MultiBodyRowSolver&) = delete;
  MultiBodyRowSolver& operator=(const MultiBodyRowSolver&) = delete;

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

  ConeClip cone_clip_;
  ContactSetup contact_setup_;
  // While set, an impulse changes the solver's copy of a multibody's velocity change only; the
  // body's own is set from it after the last iteration (solveGroupCacheFriendlyIterations).
  bool defer_body_velocity_changes_ = false;
  std::vector<btMultiBody*> row_bodies_;
  std::vector<char> body_collected_;  // by velocity index
  MultiBodyContactRows contact_rows_;
  long long rigid_manifolds_set_up_ = 0;
  long long bullet_manifolds_set_up_ = 0;
  long long deferred_solves_ = 0;
};

}  // namespace sam::sim::physics
