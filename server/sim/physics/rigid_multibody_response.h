// A multibody whose joints are all fixed (the robot: its base and blade; a cube, a wall, the floor:
// a base alone) moves as one rigid body. For every contact row the solver sets up, Bullet fills the
// row's Jacobian at each end (btMultiBody::fillConstraintJacobianMultiDof) and the end's velocity
// change for a unit impulse along it (calcAccelerationDeltasMultiDof). For a multibody with links
// the latter inverts the spatial inertia every time (two 3x3 inverses and five 3x3 products),
// though it is the same for the whole step. This class does the same arithmetic in the same order,
// on Bullet's own inline vector types, with the inverse's blocks computed once: the same bits
// (tests/server/sim/physics/rigid_multibody_response_test.cpp), at a fraction of the cost.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <LinearMath/btSpatialAlgebra.h>

#include <vector>

namespace sam::sim::physics {

class RigidMultiBodyResponse {
 public:
  // Whether this class computes `body`'s rows as Bullet does: no dofs and no kinematic link. A body
  // with links must also never sleep: Bullet then solves with the inertia it computed this step.
  static bool Covers(const btMultiBody& body);

  // Reads `body`'s pose, mass and inertia: make one after Bullet's forward kinematics of the step
  // (the start of stepSimulation's solve), as the solver's row setup does. Asserts Covers(body).
  explicit RigidMultiBodyResponse(btMultiBody& body);

  btMultiBody& body() const { return *body_; }

  // The origin of `link`'s frame (-1: the base's) in the world, where Bullet measures a row's lever.
  const btVector3& LinkOrigin(int link) const {
    return link < 0 ? body_->getBasePos() : body_->getLink(link).m_cachedWorldTransform.getOrigin();
  }

  // fillConstraintJacobianMultiDof: the row's 6 entries (angular, then linear) for a velocity
  // constrained along `normal_linear` at `point` and about `normal_angular` (world frame).
  void FillJacobian(const btVector3& point, const btVector3& normal_angular, const btVector3& normal_linear,
                    btScalar jacobian[6]) const;

  // calcAccelerationDeltasMultiDof: the change of the body's 6 velocity coordinates that a unit
  // impulse along the row `jacobian` makes.
  void UnitResponse(const btScalar jacobian[6], btScalar response[6]) const;

  // One end of a solver row, laid out in `data` as Bullet's row setup lays it out: the body's
  // velocity block (at its first row), then the row's Jacobian and unit response. Returns their
  // indices, the row's m_deltaVel?index and m_jac?index.
  void AddRowEnd(btMultiBodyJacobianData& data, const btVector3& point, const btVector3& normal_angular,
                 const btVector3& normal_linear, int& velocity_index, int& jacobian_index) const;

 private:
  // solveImatrix: result = I^-1 * force, with Bullet's shortcut for a body without links.
  void SolveInertia(const btSpatialForceVector& force, btSpatialMotionVector& result) const;

  btMultiBody* body_;
  bool moves_;  // not static or kinematic: an impulse changes its velocity
  bool has_links_;
  btMatrix3x3 base_from_world_;
  btMatrix3x3 world_from_base_;
  // What each link adds to the base's force in Bullet's downward pass, in its order: the links
  // carry no force of their own, so these are zeros, but zeros with the signs Bullet gives them.
  std::vector<btSpatialForceVector> link_force_terms_;
  // The inverse of the articulated spatial inertia, in solveImatrix's four blocks.
  btMatrix3x3 inverse_upper_left_;
  btMatrix3x3 inverse_upper_right_;
  btMatrix3x3 inverse_lower_left_;
  btMatrix3x3 inverse_lower_right_;
};

}  // namespace sam::sim::physics
