// The robot's drive: pybullet's JOINT_FIXED user constraint from the robot's base to the world
// (btMultiBodyFixedConstraint), re-aimed every physics step. Bullet's createConstraintRows works out
// the pivots, the frames and their relative Euler angles (an inverse, atan2 and asin) once for
// each of the constraint's six rows; they are the same for all six, so this class works them out
// once and sets the rows up as Bullet does: the same bits (tests/server/sim/drive_constraint_test.cpp),
// 5/6 of that work saved on every physics step.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>

namespace sam::sim {

class DriveConstraint final : public btMultiBodyFixedConstraint {
 public:
  // Fixes `link` of `body` (-1: its base) at `pivot_in_body`/`frame_in_body` to the world pose
  // `pivot_in_world`/`frame_in_world`.
  DriveConstraint(btMultiBody* body, int link, const btVector3& pivot_in_body, const btVector3& pivot_in_world,
                  const btMatrix3x3& frame_in_body, const btMatrix3x3& frame_in_world);

  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
};

}  // namespace sam::sim
