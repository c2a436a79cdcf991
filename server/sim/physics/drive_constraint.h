// The robot's drive: pybullet's JOINT_FIXED user constraint from the robot's base to the world
// (btMultiBodyFixedConstraint), re-aimed every physics step. Bullet's createConstraintRows works out
// the pivots, the frames and their relative Euler angles (an inverse, atan2 and asin) once for
// each of the constraint's six rows, and inverts the robot's spatial inertia for each; this class
// works the pose out once and takes the rows' Jacobians and unit responses from
// RigidMultiBodyResponse, and otherwise sets the rows up as Bullet does (fillMultiBodyConstraint):
// the same bits (tests/server/sim/physics/drive_constraint_test.cpp). A body RigidMultiBodyResponse does
// not cover gets Bullet's fillMultiBodyConstraint.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>

#include "server/sim/physics/rigid_multibody_response.h"

namespace sam::sim::physics {

class DriveConstraint final : public btMultiBodyFixedConstraint {
 public:
  // Fixes `link` of `body` (-1: its base) at `pivot_in_body`/`frame_in_body` to the world pose
  // `pivot_in_world`/`frame_in_world`.
  DriveConstraint(btMultiBody* body, int link, const btVector3& pivot_in_body, const btVector3& pivot_in_world,
                  const btMatrix3x3& frame_in_body, const btMatrix3x3& frame_in_world);

  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;

 private:
  // fillMultiBodyConstraint for a row from the body to the world (a bilateral, non-friction row).
  void FillRow(btMultiBodySolverConstraint& row, btMultiBodyJacobianData& data, const RigidMultiBodyResponse& body,
               const btVector3& normal_angular, const btVector3& normal_linear, const btVector3& pivot_in_world,
               btScalar position_error, const btContactSolverInfo& info, bool angular);
};

}  // namespace sam::sim::physics
