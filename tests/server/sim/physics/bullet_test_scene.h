// A small Featherstone world for the physics tests, built as the room builds its bodies: boxes as
// pybullet's createMultiBody makes them (a base alone; mass 0 makes it fixed), and a two-part
// body like the robot (a base and a link on a fixed joint), with the room's solver settings, solved
// by `Solver` in a `DynamicsWorld`.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <memory>
#include <vector>

namespace sam::sim::physics {

inline constexpr double kTestTimeStep_s = 1.0 / 240;
inline constexpr double kTestGravity_mps2 = 9.8;

template <typename Solver, typename DynamicsWorld = btMultiBodyDynamicsWorld>
class BulletTestScene {
 public:
  template <typename... SolverArgs>
  explicit BulletTestScene(SolverArgs... solver_args) : solver_(solver_args...) {
    world_.setGravity(btVector3(0, 0, -kTestGravity_mps2));
    world_.getSolverInfo().m_numIterations = 50;
    world_.getSolverInfo().m_leastSquaresResidualThreshold = 1e-7;
  }

  ~BulletTestScene() {
    for (btMultiBodyConstraint* constraint : constraints_) world_.removeMultiBodyConstraint(constraint);
    for (auto& collider : colliders_) world_.removeCollisionObject(collider.get());
    for (auto& body : bodies_) world_.removeMultiBody(body.get());
  }

  // A fixed floor, 4 m square, its top at z = 0 (friction 1).
  btMultiBody* AddFloor() { return AddBox(btVector3(2, 2, 0.5), 0, btVector3(0, 0, -0.5), 1.0); }

  btMultiBody* AddBox(const btVector3& half_extents_m, double mass_kg, const btVector3& position, double friction) {
    btCollisionShape* shape = Shape(half_extents_m);
    btVector3 inertia(0, 0, 0);
    if (mass_kg > 0) shape->calculateLocalInertia(mass_kg, inertia);
    auto body = std::make_unique<btMultiBody>(0, mass_kg, inertia, /*fixedBase=*/mass_kg == 0, /*canSleep=*/false);
    body->setBaseCollider(Collider(body.get(), -1, shape, Transform(position), friction, mass_kg == 0));
    return Finish(std::move(body), Transform(position));
  }

  // A box base with a second box on a fixed joint, at `link_offset_m` from the base's centre and
  // turned by `link_rotation` (the link's frame from the base's).
  btMultiBody* AddTwoPartBody(const btVector3& half_extents_m, double mass_kg, const btVector3& position,
                              const btVector3& link_half_extents_m, double link_mass_kg, const btVector3& link_offset_m,
                              const btQuaternion& link_rotation, double friction, bool can_sleep = false) {
    btCollisionShape* shape = Shape(half_extents_m);
    btCollisionShape* link_shape = Shape(link_half_extents_m);
    btVector3 inertia, link_inertia;
    shape->calculateLocalInertia(mass_kg, inertia);
    link_shape->calculateLocalInertia(link_mass_kg, link_inertia);
    auto body = std::make_unique<btMultiBody>(1, mass_kg, inertia, /*fixedBase=*/false, can_sleep);
    body->setupFixed(0, link_mass_kg, link_inertia, -1, link_rotation, link_offset_m, btVector3(0, 0, 0));
    const btTransform transform = Transform(position);
    body->setBaseCollider(Collider(body.get(), -1, shape, transform, friction, false));
    btTransform link_transform = transform;
    link_transform.setOrigin(position + link_offset_m);
    body->getLink(0).m_collider = Collider(body.get(), 0, link_shape, link_transform, friction, false);
    body->setHasSelfCollision(false);
    return Finish(std::move(body), transform);
  }

  void AddConstraint(btMultiBodyConstraint* constraint) {
    world_.addMultiBodyConstraint(constraint);
    constraints_.push_back(constraint);
  }

  void Step() { world_.stepSimulation(kTestTimeStep_s, 0); }

  DynamicsWorld& world() { return world_; }
  Solver& solver() { return solver_; }

 private:
  static btTransform Transform(const btVector3& position) {
    btTransform transform;
    transform.setIdentity();
    transform.setOrigin(position);
    return transform;
  }

  btCollisionShape* Shape(const btVector3& half_extents_m) {
    shapes_.push_back(std::make_unique<btBoxShape>(half_extents_m));
    return shapes_.back().get();
  }

  btMultiBodyLinkCollider* Collider(btMultiBody* body, int link, btCollisionShape* shape, const btTransform& transform,
                                    double friction, bool fixed) {
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body, link);
    collider->setCollisionShape(shape);
    collider->setWorldTransform(transform);
    collider->setFriction(friction);
    if (fixed) {
      collider->setCollisionFlags(collider->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
      world_.addCollisionObject(collider.get(), btBroadphaseProxy::StaticFilter,
                                btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    } else {
      world_.addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    }
    colliders_.push_back(std::move(collider));
    return colliders_.back().get();
  }

  btMultiBody* Finish(std::unique_ptr<btMultiBody> body, const btTransform& transform) {
    body->finalizeMultiDof();
    body->setBaseWorldTransform(transform);
    btAlignedObjectArray<btQuaternion> world_to_local;
    btAlignedObjectArray<btVector3> local_origin;
    body->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
    world_.addMultiBody(body.get());
    bodies_.push_back(std::move(body));
    return bodies_.back().get();
  }

  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_{&configuration_};
  btDbvtBroadphase broadphase_;
  Solver solver_;
  DynamicsWorld world_{&dispatcher_, &broadphase_, &solver_, &configuration_};
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBody>> bodies_;
  std::vector<btMultiBodyConstraint*> constraints_;
};

}  // namespace sam::sim::physics
