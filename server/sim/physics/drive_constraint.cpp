#include "server/sim/physics/drive_constraint.h"

#include <BulletDynamics/ConstraintSolver/btGeneric6DofSpring2Constraint.h>
#include <BulletDynamics/ConstraintSolver/btSolverBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <optional>

#include "server/sim/physics/row_dot.h"

namespace sam::sim::physics {

DriveConstraint::DriveConstraint(btMultiBody* body, int link, const btVector3& pivot_in_body,
                                 const btVector3& pivot_in_world, const btMatrix3x3& frame_in_body,
                                 const btMatrix3x3& frame_in_world)
    : btMultiBodyFixedConstraint(body, link, static_cast<btRigidBody*>(nullptr), pivot_in_body, pivot_in_world,
                                 frame_in_body, frame_in_world) {}

// Bullet 3.24's btMultiBodyFixedConstraint::createConstraintRows for a multibody fixed to the
// world, with the pose work taken out of its loop over the rows.
void DriveConstraint::createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                                           const btContactSolverInfo& info) {
  btAssert(m_bodyA != nullptr && m_bodyB == nullptr && m_rigidBodyA == nullptr && m_rigidBodyB == nullptr);
  const btVector3 pivot_in_world = m_bodyA->localPosToWorld(m_linkA, m_pivotInA);
  const btMatrix3x3 frame_in_world = m_bodyA->localFrameToWorld(m_linkA, m_frameInA);
  const btMatrix3x3 relative_rotation = frame_in_world.inverse() * m_frameInB;
  btVector3 angle_error;
  btGeneric6DofSpring2Constraint::matrixToEulerXYZ(relative_rotation, angle_error);
  // The world end of the rows is the solver's fixed body, which belongs to no rigid body.
  std::optional<RigidMultiBodyResponse> body;
  if (RigidMultiBodyResponse::Covers(*m_bodyA) && data.m_fixedBodyId >= 0 &&
      data.m_solverBodyPool->at(data.m_fixedBodyId).m_originalBody == nullptr) {
    body.emplace(*m_bodyA);
  }

  for (int i = 0; i < getNumRows(); ++i) {
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    row.m_orgConstraint = this;
    row.m_orgDofIndex = i;
    row.m_relpos1CrossNormal.setValue(0, 0, 0);
    row.m_contactNormal1.setValue(0, 0, 0);
    row.m_relpos2CrossNormal.setValue(0, 0, 0);
    row.m_contactNormal2.setValue(0, 0, 0);
    row.m_angularComponentA.setValue(0, 0, 0);
    row.m_angularComponentB.setValue(0, 0, 0);
    row.m_solverBodyIdA = data.m_fixedBodyId;
    row.m_solverBodyIdB = data.m_fixedBodyId;

    // Rows 0-2: the pivot's position along the world axes; rows 3-5: the frame's rotation about
    // its own axes.
    const bool angular = i >= 3;
    btVector3 normal_linear(0, 0, 0);
    btVector3 normal_angular(0, 0, 0);
    btScalar position_error = 0;
    if (!angular) {
      normal_linear[i] = 1;
      position_error = (pivot_in_world - m_pivotInB).dot(normal_linear);
    } else {
      normal_angular = frame_in_world.getColumn(i % 3);
      position_error = angle_error[i % 3];
    }
    if (body) {
      FillRow(row, data, *body, normal_angular, normal_linear, pivot_in_world, position_error, info, angular);
    } else {
      fillMultiBodyConstraint(row, data, nullptr, nullptr, normal_angular, normal_linear, pivot_in_world, m_pivotInB,
                              position_error, info, -m_maxAppliedImpulse, m_maxAppliedImpulse, angular);
    }
  }
}

// Bullet 3.24's btMultiBodyConstraint::fillMultiBodyConstraint with its defaults (no Jacobian
// given, relaxation 1, not friction, desired velocity 0, damping 1), end A the multibody and end B
// the solver's fixed body.
void DriveConstraint::FillRow(btMultiBodySolverConstraint& row, btMultiBodyJacobianData& data,
                              const RigidMultiBodyResponse& body, const btVector3& normal_angular,
                              const btVector3& normal_linear, const btVector3& pivot_in_world, btScalar position_error,
                              const btContactSolverInfo& info, bool angular) {
  const btScalar relaxation = 1;
  row.m_multiBodyA = m_bodyA;
  row.m_multiBodyB = m_bodyB;
  row.m_linkA = m_linkA;
  row.m_linkB = m_linkB;

  const btVector3 lever_a = pivot_in_world - body.LinkOrigin(m_linkA);
  body.AddRowEnd(data, pivot_in_world, normal_angular, normal_linear, row.m_deltaVelAindex, row.m_jacAindex);
  row.m_relpos1CrossNormal = angular ? normal_angular : lever_a.cross(normal_linear);
  row.m_contactNormal1 = normal_linear;

  const btSolverBody& world = data.m_solverBodyPool->at(row.m_solverBodyIdB);
  const btVector3 lever_b = m_pivotInB - world.getWorldTransform().getOrigin();
  const btVector3 torque_axis_b = angular ? normal_angular : lever_b.cross(normal_linear);
  row.m_angularComponentB = btVector3(0, 0, 0);
  row.m_relpos2CrossNormal = -torque_axis_b;
  row.m_contactNormal2 = -normal_linear;

  const int coordinates = m_bodyA->getNumDofs() + 6;
  const btScalar* jacobian = &data.m_jacobians[row.m_jacAindex];
  const btScalar denominator_a = RowDot(jacobian, &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex], coordinates);
  const btScalar denominator_b = 0;
  const btScalar denominator = denominator_a + denominator_b;
  row.m_jacDiagABInv = denominator > SIMD_EPSILON ? relaxation / denominator : btScalar(0);

  const btScalar relative_velocity = RowDot(m_bodyA->getVelocityVector(), jacobian, coordinates);
  row.m_friction = 0;
  row.m_appliedImpulse = 0;
  row.m_appliedPushImpulse = 0;

  const btScalar desired_velocity = 0;
  const btScalar damping = 1;
  const btScalar velocity_error = (desired_velocity - relative_velocity) * damping;
  const btScalar positional_error = -position_error * info.m_erp / info.m_timeStep;
  const btScalar penetration_impulse = positional_error * row.m_jacDiagABInv;
  const btScalar velocity_impulse = velocity_error * row.m_jacDiagABInv;
  row.m_rhs = penetration_impulse + velocity_impulse;
  row.m_rhsPenetration = 0;
  row.m_cfm = 0;
  row.m_lowerLimit = -m_maxAppliedImpulse;
  row.m_upperLimit = m_maxAppliedImpulse;
}

}  // namespace sam::sim::physics
