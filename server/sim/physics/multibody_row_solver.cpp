#include "server/sim/physics/multibody_row_solver.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <cmath>

#include "server/sim/physics/row_dot.h"

// The solver keeps a multibody's own velocity change in step with its copy (ApplyImpulse,
// solveGroupCacheFriendlyIterations) because Bullet does, and Bullet's write-back relies on it.
#ifndef DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS
#error \
    "btMultiBodyConstraintSolver.h no longer defines DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS: Bullet's write-back changed (docs/BULLET.md)"
#endif

namespace sam::sim::physics {
namespace {

inline void AddScaled(btScalar* target, const btScalar* direction, btScalar scale, int n) {
  for (int i = 0; i < n; ++i) target[i] += direction[i] * scale;
}

inline int DofsOf(const btMultiBody* body) { return body->getNumDofs() + 6; }

// A body without mass and dofs: a fixed base (pybullet's createMultiBody with mass 0, as the floor,
// walls and columns are made). Bullet's unit response of such a body is zero, so its velocity
// change is +0 and an impulse adds zeros: leaving both out gives the same bits, at about half the
// cost of a floor contact's rows. (hasFixedBase is out of line in Bullet; the mass is not.)
inline bool Immovable(const btMultiBody* body) {
  const bool immovable = body->getNumDofs() == 0 && body->getBaseMass() == 0;
  btAssert(!immovable || body->hasFixedBase());
  return immovable;
}

// A row's impulse sum clamped to [lower, upper], as Bullet clamps it; `delta` becomes the change
// actually applied.
inline void ClampTo(const btMultiBodySolverConstraint& row, btScalar sum, btScalar lower, btScalar upper,
                    btScalar& delta) {
  if (sum < lower) {
    delta = lower - row.m_appliedImpulse;
    row.m_appliedImpulse = lower;
  } else if (sum > upper) {
    delta = upper - row.m_appliedImpulse;
    row.m_appliedImpulse = upper;
  } else {
    row.m_appliedImpulse = sum;
  }
}

}  // namespace

// The members below are `inline`, the hottest always_inline: sam_sim is built -fPIC, where GCC
// does not inline an ordinary member function (it could be interposed), and as calls they cost
// more than the friction cone's trigonometry saves (docs/BENCHMARKS.md: 1.07 of Bullet's time).

// One end of a row: a multibody (its Jacobian and velocity-change entries) or a rigid body.
struct MultiBodyRowSolver::RowSide {
  btMultiBody* multibody;
  int jacobian_index;
  int velocity_index;
  int solver_body;
  const btVector3& normal;
  const btVector3& relpos_cross_normal;
  const btVector3& angular_component;
};

inline MultiBodyRowSolver::RowSide MultiBodyRowSolver::SideA(const btMultiBodySolverConstraint& row) {
  return {row.m_multiBodyA,     row.m_jacAindex,          row.m_deltaVelAindex,   row.m_solverBodyIdA,
          row.m_contactNormal1, row.m_relpos1CrossNormal, row.m_angularComponentA};
}

inline MultiBodyRowSolver::RowSide MultiBodyRowSolver::SideB(const btMultiBodySolverConstraint& row) {
  return {row.m_multiBodyB,     row.m_jacBindex,          row.m_deltaVelBindex,   row.m_solverBodyIdB,
          row.m_contactNormal2, row.m_relpos2CrossNormal, row.m_angularComponentB};
}

[[gnu::always_inline]] inline btScalar MultiBodyRowSolver::VelocityChange(const RowSide& side) {
  if (side.multibody != nullptr) {
    if (Immovable(side.multibody)) return 0;
    return RowDot(&m_data.m_jacobians[side.jacobian_index], &m_data.m_deltaVelocities[side.velocity_index],
                  DofsOf(side.multibody));
  }
  if (side.solver_body >= 0) {
    btSolverBody& body = m_tmpSolverBodyPool[side.solver_body];
    return btScalar(0) + (side.normal.dot(body.internalGetDeltaLinearVelocity()) +
                          side.relpos_cross_normal.dot(body.internalGetDeltaAngularVelocity()));
  }
  return 0;
}

[[gnu::always_inline]] inline void MultiBodyRowSolver::ApplyImpulse(const RowSide& side, btScalar impulse) {
  if (side.multibody != nullptr) {
    if (Immovable(side.multibody)) return;
    const btScalar* unit_response = &m_data.m_deltaVelocitiesUnitImpulse[side.jacobian_index];
    AddScaled(&m_data.m_deltaVelocities[side.velocity_index], unit_response, impulse, DofsOf(side.multibody));
    // As Bullet with DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS (its header defines it): the
    // multibody's own velocity change is kept up to date with the solver's copy, here or after the
    // iterations.
    if (!defer_body_velocity_changes_) side.multibody->applyDeltaVeeMultiDof2(unit_response, impulse);
  } else if (side.solver_body >= 0) {
    btSolverBody& body = m_tmpSolverBodyPool[side.solver_body];
    body.internalApplyImpulse(side.normal * body.internalGetInvMass(), side.angular_component, impulse);
  }
}

[[gnu::always_inline]] inline void MultiBodyRowSolver::ApplyImpulse(const btMultiBodySolverConstraint& row,
                                                                    btScalar impulse) {
  ApplyImpulse(SideA(row), impulse);
  ApplyImpulse(SideB(row), impulse);
}

[[gnu::always_inline]] inline btScalar MultiBodyRowSolver::UnclampedSum(const btMultiBodySolverConstraint& row,
                                                                        btScalar& delta) {
  const btScalar change_a = VelocityChange(SideA(row));
  const btScalar change_b = VelocityChange(SideB(row));
  delta = row.m_rhs - btScalar(row.m_appliedImpulse) * row.m_cfm;
  delta -= change_a * row.m_jacDiagABInv;
  delta -= change_b * row.m_jacDiagABInv;
  return btScalar(row.m_appliedImpulse) + delta;
}

inline void MultiBodyRowSolver::MarkVelocitiesChanged(const btMultiBodySolverConstraint& row) {
  if (row.m_multiBodyA != nullptr) row.m_multiBodyA->setPosUpdated(false);
  if (row.m_multiBodyB != nullptr) row.m_multiBodyB->setPosUpdated(false);
}

inline btScalar MultiBodyRowSolver::ResolveRow(const btMultiBodySolverConstraint& row) {
  btScalar delta = 0;
  const btScalar sum = UnclampedSum(row, delta);
  ClampTo(row, sum, row.m_lowerLimit, row.m_upperLimit, delta);
  ApplyImpulse(row, delta);
  return delta / row.m_jacDiagABInv;
}

inline btScalar MultiBodyRowSolver::ResolveFrictionPair(const btMultiBodySolverConstraint& first,
                                                        const btMultiBodySolverConstraint& second) {
  btScalar delta_second = 0;
  const btScalar sum_second = UnclampedSum(second, delta_second);
  btScalar delta_first = 0;
  const btScalar sum_first = UnclampedSum(first, delta_first);

  const btScalar magnitude_sq = sum_first * sum_first + sum_second * sum_second;
  if (magnitude_sq >= first.m_lowerLimit * second.m_lowerLimit) {
    // Outside the cone (the limits are -mu N): both rows are scaled back onto it along the
    // direction of the pair's impulse. Bullet takes that direction's sine and cosine as
    // sin(atan2(first, second)) and cos(...); the quotients below are the same numbers to a
    // rounding, at a fraction of the cost (atan2 of (0, 0) is 0: sine 0, cosine 1).
    btScalar sine = 0, cosine = 1;
    if (cone_clip_ == ConeClip::kAtan2) {
      const btScalar angle = std::atan2(sum_first, sum_second);
      sine = std::sin(angle);
      cosine = std::cos(angle);
    } else if (magnitude_sq > 0) {
      const btScalar magnitude = std::sqrt(magnitude_sq);
      sine = sum_first / magnitude;
      cosine = sum_second / magnitude;
    }
    const btScalar first_bound = std::abs(first.m_lowerLimit * sine);
    const btScalar second_bound = std::abs(second.m_lowerLimit * cosine);
    ClampTo(first, sum_first, -first_bound, first_bound, delta_first);
    ClampTo(second, sum_second, -second_bound, second_bound, delta_second);
  } else {
    first.m_appliedImpulse = sum_first;
    second.m_appliedImpulse = sum_second;
  }
  ApplyImpulse(first, delta_first);
  ApplyImpulse(second, delta_second);
  return delta_first / first.m_jacDiagABInv + delta_second / second.m_jacDiagABInv;
}

void MultiBodyRowSolver::CollectRowBodies() {
  row_bodies_.clear();
  body_collected_.assign(m_data.m_deltaVelocities.size(), 0);
  auto collect = [this](btMultiBody* body) {
    if (body == nullptr) return;
    const int index = body->getCompanionId();
    btAssert(index >= 0 && index < static_cast<int>(body_collected_.size()));
    if (body_collected_[index] != 0) return;
    body_collected_[index] = 1;
    row_bodies_.push_back(body);
  };
  for (const btMultiBodyConstraintArray* rows :
       {&m_multiBodyNonContactConstraints, &m_multiBodyNormalContactConstraints, &m_multiBodyFrictionContactConstraints,
        &m_multiBodyTorsionalFrictionContactConstraints, &m_multiBodySpinningFrictionContactConstraints}) {
    for (int j = 0; j < rows->size(); ++j) {
      collect((*rows)[j].m_multiBodyA);
      collect((*rows)[j].m_multiBodyB);
    }
  }
}

void MultiBodyRowSolver::convertContacts(btPersistentManifold** manifolds, int num_manifolds,
                                         const btContactSolverInfo& info) {
  if (contact_setup_ == ContactSetup::kBullet) {
    bullet_manifolds_set_up_ += num_manifolds;
    btMultiBodyConstraintSolver::convertContacts(manifolds, num_manifolds, info);
    return;
  }
  contact_rows_.StartIsland();
  for (int i = 0; i < num_manifolds; ++i) {
    btPersistentManifold* manifold = manifolds[i];
    if (btMultiBodyLinkCollider::upcast(manifold->getBody0()) == nullptr &&
        btMultiBodyLinkCollider::upcast(manifold->getBody1()) == nullptr) {
      ++bullet_manifolds_set_up_;
      convertContact(manifold, info);
    } else if (contact_rows_.Covers(*manifold, info)) {
      ++rigid_manifolds_set_up_;
      contact_rows_.SetUp(*manifold, info);
    } else {
      ++bullet_manifolds_set_up_;
      convertMultiBodyContact(manifold, info);
    }
  }
  // The joint and drive rows, and their warm start, after the contacts, as Bullet does.
  btMultiBodyConstraintSolver::convertContacts(nullptr, 0, info);
}

btScalar MultiBodyRowSolver::solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int num_bodies,
                                                               btPersistentManifold** manifolds, int num_manifolds,
                                                               btTypedConstraint** constraints, int num_constraints,
                                                               const btContactSolverInfo& info, btIDebugDraw* debug) {
  // Each multibody's own velocity change and the solver's copy of it get the same terms in the same
  // order, the solver's from +0 (its block is new this setup). If the body's starts at +0 too (it
  // is zeroed after every step; only a warm start in the setup would have moved it), the two sums
  // come out the same bits, and a sum from +0 is never -0, so adding the solver's to the body's
  // once at the end gives the body's exactly.
  CollectRowBodies();
  defer_body_velocity_changes_ = true;
  for (const btMultiBody* body : row_bodies_) {
    const btScalar* change = body->getDeltaVelocityVector();
    for (int i = 0; i < DofsOf(body); ++i) {
      if (change[i] != 0 || std::signbit(change[i])) defer_body_velocity_changes_ = false;
    }
  }
  const btScalar residual =
      btSequentialImpulseConstraintSolver::solveGroupCacheFriendlyIterations(bodies, num_bodies, manifolds,
                                                                             num_manifolds, constraints,
                                                                             num_constraints, info, debug);
  if (defer_body_velocity_changes_) {
    ++deferred_solves_;
    for (btMultiBody* body : row_bodies_) {
      body->applyDeltaVeeMultiDof2(&m_data.m_deltaVelocities[body->getCompanionId()], 1);
    }
    defer_body_velocity_changes_ = false;
  }
  return residual;
}

btScalar MultiBodyRowSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                                  btPersistentManifold** manifolds, int num_manifolds,
                                                  btTypedConstraint** constraints, int num_constraints,
                                                  const btContactSolverInfo& info, btIDebugDraw* debug) {
  // Rows between rigid bodies (a room has none; kept for any that come).
  btScalar residual_sq =
      btSequentialImpulseConstraintSolver::solveSingleIteration(iteration, bodies, num_bodies, manifolds, num_manifolds,
                                                                constraints, num_constraints, info, debug);

  // Joint and drive rows, alternating their order from one iteration to the next.
  btScalar non_contact_sq = 0;
  const int num_non_contact = m_multiBodyNonContactConstraints.size();
  for (int inner = 0; inner < info.m_numNonContactInnerIterations; ++inner) {
    non_contact_sq = 0;
    for (int j = 0; j < num_non_contact; ++j) {
      const int index = (iteration & 1) != 0 ? j : num_non_contact - 1 - j;
      const btMultiBodySolverConstraint& row = m_multiBodyNonContactConstraints[index];
      const btScalar residual = ResolveRow(row);
      non_contact_sq = btMax(non_contact_sq, residual * residual);
      MarkVelocitiesChanged(row);
    }
  }
  residual_sq = btMax(residual_sq, non_contact_sq);

  const bool iterate = iteration < info.m_numIterations;
  for (int j = 0; j < m_multiBodyNormalContactConstraints.size(); ++j) {
    const btMultiBodySolverConstraint& row = m_multiBodyNormalContactConstraints[j];
    const btScalar residual = iterate ? ResolveRow(row) : btScalar(0);
    residual_sq = btMax(residual_sq, residual * residual);
    MarkVelocitiesChanged(row);
  }
  if (!iterate) return residual_sq;

  // A friction row's limits follow the impulse of its contact's normal row: +-(mu x impulse).
  auto normal_impulse_of = [this](const btMultiBodySolverConstraint& row) {
    return btScalar(m_multiBodyNormalContactConstraints[row.m_frictionIndex].m_appliedImpulse);
  };
  auto set_limits = [](btMultiBodySolverConstraint& row, btScalar normal_impulse) {
    row.m_lowerLimit = -(row.m_friction * normal_impulse);
    row.m_upperLimit = row.m_friction * normal_impulse;
  };
  // Rows resolved one at a time, while their contact presses.
  auto resolve_single_rows = [&](btMultiBodyConstraintArray& rows) {
    for (int j = 0; j < rows.size(); ++j) {
      btMultiBodySolverConstraint& row = rows[j];
      const btScalar normal_impulse = normal_impulse_of(row);
      if (normal_impulse <= 0) continue;
      set_limits(row, normal_impulse);
      const btScalar residual = ResolveRow(row);
      residual_sq = btMax(residual_sq, residual * residual);
      MarkVelocitiesChanged(row);
    }
  };
  // Rows stored in pairs (the two directions of one contact), clipped together to the cone.
  auto resolve_row_pairs = [&](btMultiBodyConstraintArray& rows, bool only_while_pressing) {
    for (int j = 0; j + 1 < rows.size(); j += 2) {
      btMultiBodySolverConstraint& first = rows[j];
      btMultiBodySolverConstraint& second = rows[j + 1];
      const btScalar normal_impulse = normal_impulse_of(first);
      if (only_while_pressing && normal_impulse <= 0) continue;
      if (first.m_frictionIndex != second.m_frictionIndex) continue;
      // A contact that does not press and whose friction holds no impulse: the cone of radius
      // zero would leave both rows at zero and move nothing (a fifth of the pairs in a room).
      if (normal_impulse == 0 && first.m_appliedImpulse == 0 && second.m_appliedImpulse == 0) continue;
      set_limits(first, normal_impulse);
      set_limits(second, normal_impulse);
      const btScalar residual = ResolveFrictionPair(first, second);
      residual_sq = btMax(residual_sq, residual * residual);
      MarkVelocitiesChanged(first);
      MarkVelocitiesChanged(second);
    }
  };
  const bool cone_friction = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) != 0 &&
                             (info.m_solverMode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION) == 0;
  if (!cone_friction) {
    resolve_single_rows(m_multiBodyFrictionContactConstraints);
    return residual_sq;
  }
  resolve_single_rows(m_multiBodySpinningFrictionContactConstraints);
  resolve_row_pairs(m_multiBodyTorsionalFrictionContactConstraints, /*only_while_pressing=*/true);
  // Bullet clips sliding friction even where the contact no longer presses (limits of zero).
  resolve_row_pairs(m_multiBodyFrictionContactConstraints, /*only_while_pressing=*/false);
  return residual_sq;
}

}  // namespace sam::sim::physics
