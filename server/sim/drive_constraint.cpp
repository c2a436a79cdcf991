#include "server/sim/drive_constraint.h"

#include <BulletDynamics/ConstraintSolver/btGeneric6DofSpring2Constraint.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>

namespace sam::sim {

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

    btVector3 normal_linear(0, 0, 0);
    btVector3 normal_angular(0, 0, 0);
    if (i < 3) {
      // Rows 0-2: the pivot's position along the world axes.
      normal_linear[i] = 1;
      const btScalar position_error = (pivot_in_world - m_pivotInB).dot(normal_linear);
      fillMultiBodyConstraint(row, data, nullptr, nullptr, normal_angular, normal_linear, pivot_in_world, m_pivotInB,
                              position_error, info, -m_maxAppliedImpulse, m_maxAppliedImpulse);
    } else {
      // Rows 3-5: the frame's rotation about its own axes.
      normal_angular = frame_in_world.getColumn(i % 3);
      fillMultiBodyConstraint(row, data, nullptr, nullptr, normal_angular, normal_linear, pivot_in_world, m_pivotInB,
                              angle_error[i % 3], info, -m_maxAppliedImpulse, m_maxAppliedImpulse,
                              /*angConstraint=*/true);
    }
  }
}

}  // namespace sam::sim
