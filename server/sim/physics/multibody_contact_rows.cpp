#include "server/sim/physics/multibody_contact_rows.h"

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "server/sim/physics/row_dot.h"

namespace sam::sim::physics {
namespace {

constexpr int kSettingsNotCovered = SOLVER_USE_ARTICULATED_WARMSTARTING | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;

// btSequentialImpulseConstraintSolver::restitutionCurve (protected there).
btScalar RestitutionCurve(btScalar relative_velocity, btScalar restitution, btScalar velocity_threshold) {
  if (btFabs(relative_velocity) < velocity_threshold) return 0.;
  return restitution * -relative_velocity;
}

}  // namespace

const RigidMultiBodyResponse* MultiBodyContactRows::ResponseOf(btMultiBody& body) {
  for (const RigidMultiBodyResponse& response : responses_) {
    if (&response.body() == &body) return &response;
  }
  if (!RigidMultiBodyResponse::Covers(body)) return nullptr;
  return &responses_.emplace_back(body);
}

bool MultiBodyContactRows::Covers(const btPersistentManifold& manifold, const btContactSolverInfo& info) {
  if ((info.m_solverMode & kSettingsNotCovered) != 0) return false;
  const btMultiBodyLinkCollider* collider_a = btMultiBodyLinkCollider::upcast(manifold.getBody0());
  const btMultiBodyLinkCollider* collider_b = btMultiBodyLinkCollider::upcast(manifold.getBody1());
  if (collider_a == nullptr || collider_b == nullptr) return false;
  if (collider_a->hasAnisotropicFriction() || collider_b->hasAnisotropicFriction()) return false;
  if (ResponseOf(*collider_a->m_multiBody) == nullptr || ResponseOf(*collider_b->m_multiBody) == nullptr) return false;
  for (int j = 0; j < manifold.getNumContacts(); ++j) {
    const btManifoldPoint& point = manifold.getContactPoint(j);
    if (point.m_combinedSpinningFriction > 0 || point.m_combinedRollingFriction > 0) return false;
  }
  return true;
}

void MultiBodyContactRows::SetUp(btPersistentManifold& manifold, const btContactSolverInfo& info) {
  const btMultiBodyLinkCollider* collider_a = btMultiBodyLinkCollider::upcast(manifold.getBody0());
  const btMultiBodyLinkCollider* collider_b = btMultiBodyLinkCollider::upcast(manifold.getBody1());
  const ManifoldEnds ends{ResponseOf(*collider_a->m_multiBody), collider_a->m_link,
                          ResponseOf(*collider_b->m_multiBody), collider_b->m_link};
  const bool two_directions = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) != 0;
  for (int j = 0; j < manifold.getNumContacts(); ++j) {
    btManifoldPoint& point = manifold.getContactPoint(j);
    if (point.getDistance() > manifold.getContactProcessingThreshold()) {
      // Bullet forgets the warm start of a point it does not solve.
      point.m_appliedImpulse = 0;
      point.m_prevRHS = 0;
      continue;
    }
    btScalar relaxation = 0;
    const int normal_row = normal_rows_.size();
    btMultiBodySolverConstraint& row = NewRow(normal_rows_, ends, point);
    SetUpRow(row, ends, point.m_normalWorldOnB, point, info, relaxation, /*is_friction=*/false);
    row.m_frictionIndex = friction_rows_.size();

    btPlaneSpace1(point.m_normalWorldOnB, point.m_lateralFrictionDir1, point.m_lateralFrictionDir2);
    point.m_lateralFrictionDir1.normalize();
    point.m_lateralFrictionDir2.normalize();
    const btVector3* directions[2] = {&point.m_lateralFrictionDir1, &point.m_lateralFrictionDir2};
    for (int d = 0; d < (two_directions ? 2 : 1); ++d) {
      btMultiBodySolverConstraint& friction = NewRow(friction_rows_, ends, point);
      friction.m_frictionIndex = normal_row;
      SetUpRow(friction, ends, *directions[d], point, info, relaxation, /*is_friction=*/true);
    }
    if (two_directions && (info.m_solverMode & SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION) != 0) {
      point.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
    }
  }
}

btMultiBodySolverConstraint& MultiBodyContactRows::NewRow(btMultiBodyConstraintArray& rows, const ManifoldEnds& ends,
                                                          btManifoldPoint& point) {
  btMultiBodySolverConstraint& row = rows.expandNonInitializing();
  row.m_orgConstraint = nullptr;
  row.m_orgDofIndex = -1;
  row.m_solverBodyIdA = -1;
  row.m_solverBodyIdB = -1;
  row.m_multiBodyA = &ends.a->body();
  row.m_linkA = ends.link_a;
  row.m_multiBodyB = &ends.b->body();
  row.m_linkB = ends.link_b;
  row.m_originalContactPoint = &point;
  return row;
}

void MultiBodyContactRows::SetUpRow(btMultiBodySolverConstraint& row, const ManifoldEnds& ends, const btVector3& normal,
                                    btManifoldPoint& point, const btContactSolverInfo& info, btScalar& relaxation,
                                    bool is_friction) {
  relaxation = info.m_sor;
  const btScalar inverse_time_step = btScalar(1) / info.m_timeStep;

  // The row's softness: cfm = 1 / (dt kp + kd), erp = dt kp / (dt kp + kd).
  btScalar cfm = 0;
  btScalar erp = 0;
  if (is_friction) {
    cfm = info.m_frictionCFM;
    erp = info.m_frictionERP;
  } else {
    cfm = info.m_globalCfm;
    erp = info.m_erp2;
    if ((point.m_contactPointFlags & (BT_CONTACT_FLAG_HAS_CONTACT_CFM | BT_CONTACT_FLAG_HAS_CONTACT_ERP)) != 0) {
      if ((point.m_contactPointFlags & BT_CONTACT_FLAG_HAS_CONTACT_CFM) != 0) cfm = point.m_contactCFM;
      if ((point.m_contactPointFlags & BT_CONTACT_FLAG_HAS_CONTACT_ERP) != 0) erp = point.m_contactERP;
    } else if ((point.m_contactPointFlags & BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING) != 0) {
      btScalar denominator = info.m_timeStep * point.m_combinedContactStiffness1 + point.m_combinedContactDamping1;
      if (denominator < SIMD_EPSILON) denominator = SIMD_EPSILON;
      cfm = btScalar(1) / denominator;
      erp = (info.m_timeStep * point.m_combinedContactStiffness1) / denominator;
    }
  }
  cfm *= inverse_time_step;

  const btVector3 lever_a = point.getPositionWorldOnA() - ends.a->LinkOrigin(row.m_linkA);
  ends.a->AddRowEnd(data_, point.getPositionWorldOnA(), btVector3(0, 0, 0), normal, row.m_deltaVelAindex,
                    row.m_jacAindex);
  row.m_relpos1CrossNormal = lever_a.cross(normal);
  row.m_contactNormal1 = normal;
  const btVector3 lever_b = point.getPositionWorldOnB() - ends.b->LinkOrigin(row.m_linkB);
  ends.b->AddRowEnd(data_, point.getPositionWorldOnB(), btVector3(0, 0, 0), -normal, row.m_deltaVelBindex,
                    row.m_jacBindex);
  row.m_relpos2CrossNormal = -lever_b.cross(normal);
  row.m_contactNormal2 = -normal;

  const btMultiBody& body_a = ends.a->body();
  const btMultiBody& body_b = ends.b->body();
  const int coordinates_a = body_a.getNumDofs() + 6;
  const int coordinates_b = body_b.getNumDofs() + 6;
  const btScalar* jacobian_a = &data_.m_jacobians[row.m_jacAindex];
  const btScalar* jacobian_b = &data_.m_jacobians[row.m_jacBindex];
  const btScalar denominator_a =
      RowDot(jacobian_a, &data_.m_deltaVelocitiesUnitImpulse[row.m_jacAindex], coordinates_a);
  const btScalar denominator_b =
      RowDot(jacobian_b, &data_.m_deltaVelocitiesUnitImpulse[row.m_jacBindex], coordinates_b);
  const btScalar denominator = denominator_a + denominator_b + cfm;
  // A singular (redundant) row is switched off.
  row.m_jacDiagABInv = denominator > SIMD_EPSILON ? relaxation / denominator : btScalar(0);

  btScalar distance = 0;
  if (!is_friction) {
    distance = point.getDistance() + info.m_linearSlop;
  } else if ((point.m_contactPointFlags & BT_CONTACT_FLAG_FRICTION_ANCHOR) != 0) {
    distance = (point.getPositionWorldOnA() - point.getPositionWorldOnB()).dot(normal);
  }

  // End B's terms continue end A's sum, as Bullet adds them.
  btScalar relative_velocity = RowDot(body_a.getVelocityVector(), jacobian_a, coordinates_a);
  const btScalar* velocity_b = body_b.getVelocityVector();
  for (int i = 0; i < coordinates_b; ++i) relative_velocity += velocity_b[i] * jacobian_b[i];
  row.m_friction = point.m_combinedFriction;
  btScalar restitution = 0;
  if (!is_friction) {
    restitution = RestitutionCurve(relative_velocity, point.m_combinedRestitution, info.m_restitutionVelocityThreshold);
    if (restitution <= btScalar(0)) restitution = 0;
  }

  btScalar positional_error = 0;
  btScalar velocity_error = restitution - relative_velocity;
  if (!is_friction && distance > 0) {
    // Not yet touching: the row only keeps the gap from closing within the step.
    velocity_error -= distance / info.m_timeStep;
  } else {
    positional_error = -distance * erp / info.m_timeStep;
  }
  const btScalar penetration_impulse = positional_error * row.m_jacDiagABInv;
  const btScalar velocity_impulse = velocity_error * row.m_jacDiagABInv;
  row.m_rhs = penetration_impulse + velocity_impulse;
  row.m_rhsPenetration = 0;
  if (is_friction) {
    row.m_lowerLimit = -row.m_friction;
    row.m_upperLimit = row.m_friction;
  } else {
    row.m_lowerLimit = 0;
    row.m_upperLimit = 1e10f;
  }
  row.m_cfm = cfm * row.m_jacDiagABInv;
  // Without articulated warm-starting every multibody row starts from zero.
  row.m_appliedImpulse = 0;
  row.m_appliedPushImpulse = 0;
}

}  // namespace sam::sim::physics
