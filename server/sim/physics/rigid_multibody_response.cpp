#include "server/sim/physics/rigid_multibody_response.h"

namespace sam::sim::physics {
namespace {

btMatrix3x3 Diagonal(btScalar x, btScalar y, btScalar z) { return btMatrix3x3(x, 0, 0, 0, y, 0, 0, 0, z); }

// Bullet's transformation from a link's parent frame to its own (the cached rotation and offset
// its forward kinematics keeps; a fixed joint's never change).
btSpatialTransformationMatrix FromParent(const btMultibodyLink& link) {
  btSpatialTransformationMatrix from_parent;
  from_parent.m_rotMat = btMatrix3x3(link.m_cachedRotParentToThis);
  from_parent.m_trnVec = link.m_cachedRVector;
  return from_parent;
}

}  // namespace

bool RigidMultiBodyResponse::Covers(const btMultiBody& body) {
  if (body.getNumDofs() != 0) return false;
  for (int i = 0; i < body.getNumLinks(); ++i) {
    if (body.isLinkAndAllAncestorsKinematic(i)) return false;
  }
  return body.getNumLinks() == 0 || !body.getCanSleep();
}

RigidMultiBodyResponse::RigidMultiBodyResponse(btMultiBody& body)
    : body_(&body), moves_(!body.isBaseStaticOrKinematic()), has_links_(body.getNumLinks() > 0) {
  btAssert(Covers(body));
  // forwardKinematics caches this rotation at the start of every step.
  base_from_world_ = btMatrix3x3(body.getWorldToBaseRot());
  world_from_base_ = base_from_world_.transpose();

  // calcAccelerationDeltasMultiDof's downward pass, which carries each link's force (zero) to its
  // parent: what reaches the base is kept, in the order Bullet adds it.
  const int num_links = body.getNumLinks();
  std::vector<btSpatialForceVector> link_forces(num_links);
  for (int i = num_links - 1; i >= 0; --i) {
    const btMultibodyLink& link = body.getLink(i);
    btSpatialForceVector carried;
    FromParent(link).transformInverse(link_forces[i], carried);
    if (link.m_parent >= 0) {
      link_forces[link.m_parent] += carried;
    } else {
      link_force_terms_.push_back(carried);
    }
  }

  if (!moves_ || !has_links_) return;
  // The articulated inertia of a body whose joints are fixed, as computeAccelerations... builds it
  // (each link's inertia carried to its parent), then solveImatrix's inverse of it.
  std::vector<btSymmetricSpatialDyad> inertia(num_links + 1);
  const btMatrix3x3 zero(0, 0, 0, 0, 0, 0, 0, 0, 0);
  const btScalar base_mass = body.getBaseMass();
  const btVector3& base_inertia = body.getBaseInertia();
  inertia[0].setMatrix(zero, Diagonal(base_mass, base_mass, base_mass),
                       Diagonal(base_inertia[0], base_inertia[1], base_inertia[2]));
  for (int i = 0; i < num_links; ++i) {
    const btMultibodyLink& link = body.getLink(i);
    inertia[i + 1].setMatrix(zero, Diagonal(link.m_mass, link.m_mass, link.m_mass),
                             Diagonal(link.m_inertiaLocal[0], link.m_inertiaLocal[1], link.m_inertiaLocal[2]));
  }
  for (int i = num_links - 1; i >= 0; --i) {
    const btMultibodyLink& link = body.getLink(i);
    const btSymmetricSpatialDyad carried = inertia[i + 1];
    FromParent(link).transformInverse(carried, inertia[link.m_parent + 1], btSpatialTransformationMatrix::Add);
  }
  const btMatrix3x3& top_left = inertia[0].m_topLeftMat;
  const btMatrix3x3& top_right = inertia[0].m_topRightMat;
  const btMatrix3x3& lower_left = inertia[0].m_bottomLeftMat;
  const btMatrix3x3 lower_right = inertia[0].m_topLeftMat.transpose();

  const btMatrix3x3 top_right_inverse_negated = top_right.inverse() * btScalar(-1);
  btMatrix3x3 product = lower_right * top_right_inverse_negated;
  inverse_upper_right_ = (product * top_left + lower_left).inverse();
  product = inverse_upper_right_ * lower_right;
  inverse_upper_left_ = product * top_right_inverse_negated;
  inverse_lower_right_ = inverse_upper_left_.transpose();
  product = top_left * inverse_upper_left_;
  product[0][0] -= 1.0;
  product[1][1] -= 1.0;
  product[2][2] -= 1.0;
  inverse_lower_left_ = top_right_inverse_negated * product;
}

void RigidMultiBodyResponse::FillJacobian(const btVector3& point, const btVector3& normal_angular,
                                          const btVector3& normal_linear, btScalar jacobian[6]) const {
  const btVector3 lever = point - body_->getBasePos();
  const btVector3 angular = lever.cross(normal_linear);
  jacobian[0] = angular[0] + normal_angular[0];
  jacobian[1] = angular[1] + normal_angular[1];
  jacobian[2] = angular[2] + normal_angular[2];
  jacobian[3] = normal_linear[0];
  jacobian[4] = normal_linear[1];
  jacobian[5] = normal_linear[2];
}

void RigidMultiBodyResponse::SolveInertia(const btSpatialForceVector& force, btSpatialMotionVector& result) const {
  if (!has_links_) {
    const btVector3& inertia = body_->getBaseInertia();
    const btScalar mass = body_->getBaseMass();
    if (inertia[0] >= SIMD_EPSILON && inertia[1] >= SIMD_EPSILON && inertia[2] >= SIMD_EPSILON) {
      result.setAngular(force.getAngular() / inertia);
    } else {
      result.setAngular(btVector3(0, 0, 0));
    }
    if (mass >= SIMD_EPSILON) {
      result.setLinear(force.getLinear() / mass);
    } else {
      result.setLinear(btVector3(0, 0, 0));
    }
    return;
  }
  btVector3 top = inverse_upper_left_ * force.getLinear();
  btVector3 term = inverse_upper_right_ * force.getAngular();
  top += term;
  btVector3 bottom = inverse_lower_left_ * force.getLinear();
  term = inverse_lower_right_ * force.getAngular();
  bottom += term;
  result.setVector(top, bottom);
}

void RigidMultiBodyResponse::UnitResponse(const btScalar jacobian[6], btScalar response[6]) const {
  btSpatialForceVector base_force;
  if (moves_) {
    btSpatialTransformationMatrix from_world;
    from_world.m_rotMat = base_from_world_;
    from_world.transformRotationOnly(btSpatialForceVector(-jacobian[0], -jacobian[1], -jacobian[2], -jacobian[3],
                                                          -jacobian[4], -jacobian[5]),
                                     base_force);
  }
  for (const btSpatialForceVector& term : link_force_terms_) base_force += term;

  btSpatialMotionVector acceleration;
  if (moves_) {
    btSpatialMotionVector solved;
    SolveInertia(base_force, solved);
    acceleration = -solved;
  }
  const btVector3 angular = world_from_base_ * acceleration.getAngular();
  const btVector3 linear = world_from_base_ * acceleration.getLinear();
  response[0] = angular[0];
  response[1] = angular[1];
  response[2] = angular[2];
  response[3] = linear[0];
  response[4] = linear[1];
  response[5] = linear[2];
}

void RigidMultiBodyResponse::AddRowEnd(btMultiBodyJacobianData& data, const btVector3& point,
                                       const btVector3& normal_angular, const btVector3& normal_linear,
                                       int& velocity_index, int& jacobian_index) const {
  const int num_coordinates = body_->getNumDofs() + 6;
  velocity_index = body_->getCompanionId();
  if (velocity_index < 0) {
    velocity_index = data.m_deltaVelocities.size();
    body_->setCompanionId(velocity_index);
    data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + num_coordinates);
  }
  jacobian_index = data.m_jacobians.size();
  data.m_jacobians.resize(data.m_jacobians.size() + num_coordinates);
  data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + num_coordinates);
  btScalar* jacobian = &data.m_jacobians[jacobian_index];
  FillJacobian(point, normal_angular, normal_linear, jacobian);
  UnitResponse(jacobian, &data.m_deltaVelocitiesUnitImpulse[jacobian_index]);
}

}  // namespace sam::sim::physics
