// Simulation islands formed by contact points. Bullet joins two bodies into one island when their
// bounding boxes overlap (btSimulationIslandManager::findUnions walks the broadphase's pairs), so a
// resting cube near the robot stays awake and costs 50 solver iterations every physics step. Here
// only bodies with contact points between them share an island (the solver's rows are the same
// either way: rows come from contact points), so resting cubes sleep until something touches them.
#pragma once

#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

namespace sam::sim::physics {

// btSimulationIslandManager::updateActivationState (Bullet 3.24, with its static-object
// optimization) with the union of islands taken over manifolds with contact points instead of
// over the broadphase's overlapping pairs.
class ContactIslands final : public btSimulationIslandManager {
 public:
  void updateActivationState(btCollisionWorld* collision_world, btDispatcher* dispatcher) override;
};

// A btMultiBodyDynamicsWorld whose simulation islands are ContactIslands.
class MultiBodyWorldWithContactIslands final : public btMultiBodyDynamicsWorld {
 public:
  MultiBodyWorldWithContactIslands(btDispatcher* dispatcher, btBroadphaseInterface* broadphase,
                                   btMultiBodyConstraintSolver* solver, btCollisionConfiguration* configuration);

 private:
  ContactIslands islands_;
};

}  // namespace sam::sim::physics
