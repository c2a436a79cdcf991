#include "server/sim/physics/contact_islands.h"

#include <BulletCollision/BroadphaseCollision/btDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

namespace sam::sim::physics {

void ContactIslands::updateActivationState(btCollisionWorld* collision_world, btDispatcher* dispatcher) {
  btCollisionObjectArray& objects = collision_world->getCollisionObjectArray();
  int index = 0;
  for (int i = 0; i < objects.size(); ++i) {
    btCollisionObject* object = objects[i];
    if (!object->isStaticOrKinematicObject()) object->setIslandTag(index++);
    object->setCompanionId(-1);
    object->setHitFraction(1);
  }
  initUnionFind(index);
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    if (manifold->getNumContacts() == 0) continue;
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    if (a->mergesSimulationIslands() && b->mergesSimulationIslands()) {
      getUnionFind().unite(a->getIslandTag(), b->getIslandTag());
    }
  }
}

MultiBodyWorldWithContactIslands::MultiBodyWorldWithContactIslands(btDispatcher* dispatcher,
                                                                   btBroadphaseInterface* broadphase,
                                                                   btMultiBodyConstraintSolver* solver,
                                                                   btCollisionConfiguration* configuration)
    : btMultiBodyDynamicsWorld(dispatcher, broadphase, solver, configuration) {
  // btDiscreteDynamicsWorld made its own manager and owns it: freed as its destructor frees it,
  // then replaced by this world's member, which the base must not free.
  if (m_ownsIslandManager) {
    m_islandManager->~btSimulationIslandManager();
    btAlignedFree(m_islandManager);
  }
  m_islandManager = &islands_;
  m_ownsIslandManager = false;
}

}  // namespace sam::sim::physics
