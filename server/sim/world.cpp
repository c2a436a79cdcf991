#include "server/sim/world.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <cassert>
#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>

#include "server/sim/constants.h"
#include "server/sim/environment.h"
#include "server/sim/physics/contact_islands.h"
#include "server/sim/physics/drive_constraint.h"
#include "server/sim/physics/multibody_row_solver.h"

// The broadphase's AABB padding, a process-wide Bullet global; pybullet sets it to 0 at reset.
extern btScalar gDbvtMargin;

namespace sam::sim {
namespace {

// pybullet's default collision margin for shapes it makes (createCollisionShape, URDF shapes).
constexpr double kShapeMargin_m = 0.001;
constexpr double kFloorThickness_m = 1.0;  // the authors' plane.urdf: a box 10 units tall at 0.1 scale
constexpr double kFloorFriction = 1.0;     // plane.urdf's <lateral_friction value="1"/>
constexpr double kBodyFriction = 0.5;      // Bullet's default, which every other body keeps
constexpr double kReceptacleMass_kg = 0.01;
constexpr int kCylinderFacets = 32;
// A cube sleeps after this long with |v|^2 + |omega|^2 below the threshold (m^2/s^2 + rad^2/s^2):
// 1 cm/s, from which a sliding cube stops within 2 ms on this floor (friction 0.5 x 1).
constexpr double kCubeSleepMotion = 1e-4;
constexpr double kCubeSleepAfter_s = 0.1;  // pybullet's URDF cylinder: a convex hull of 32 facets
constexpr int kCubeTag = 1;
constexpr int kObstacleTag = 2;
constexpr int kRobotTag = 3;
constexpr int kFloorTag = 4;

void ConfigureBulletOnce() {
  static std::once_flag once;
  std::call_once(once, [] { gDbvtMargin = 0; });
}

double YawOf(const btQuaternion& q) {
  const btScalar siny = 2 * (q.w() * q.z() + q.x() * q.y());
  const btScalar cosy = 1 - 2 * (q.y() * q.y() + q.z() * q.z());
  return std::atan2(siny, cosy);
}

btTransform PlanarTransform(double x, double y, double z, double yaw) {
  btTransform transform;
  transform.setIdentity();
  transform.setOrigin(btVector3(x, y, z));
  transform.setRotation(btQuaternion(btVector3(0, 0, 1), yaw));
  return transform;
}

btMatrix3x3 YawBasis(double yaw) { return btMatrix3x3(btQuaternion(btVector3(0, 0, 1), yaw)); }

// Bullet's default pools (4096 manifolds and algorithms) cost ~20 ms of page faults per world;
// a room has tens of bodies, and the pools fall back to the heap when full.
btDefaultCollisionConstructionInfo SmallPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 256;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 256;
  return info;
}

// The solver settings pybullet's physics server gives a world at reset
// (PhysicsServerCommandProcessor::createEmptyDynamicsWorld).
void UsePybulletSolverSettings(btMultiBodyDynamicsWorld& world) {
  btContactSolverInfo& info = world.getSolverInfo();
  info.m_erp2 = 0.08;
  info.m_frictionERP = 0.2;
  info.m_linearSlop = 0.00001;
  info.m_numIterations = 50;
  info.m_minimumSolverBatchSize = 0;
  info.m_warmstartingFactor = 0.1;
  info.m_leastSquaresResidualThreshold = 1e-7;
  world.setForceUpdateAllAabbs(false);
}

std::unique_ptr<btMultiBodyConstraintSolver> MakeSolver(physics::SolverChoice choice) {
  using physics::MultiBodyRowSolver;
  switch (choice) {
    case physics::SolverChoice::kExtensions:
      return std::make_unique<MultiBodyRowSolver>(MultiBodyRowSolver::ConeClip::kSumOverMagnitude);
    case physics::SolverChoice::kExtensionsWithBulletArithmetic:
      return std::make_unique<MultiBodyRowSolver>(MultiBodyRowSolver::ConeClip::kAtan2);
    case physics::SolverChoice::kBullet: return std::make_unique<btMultiBodyConstraintSolver>();
  }
  throw std::invalid_argument("World: solver choice " + std::to_string(static_cast<int>(choice)) +
                              " is none of kExtensions, kExtensionsWithBulletArithmetic, kBullet");
}

// A fixed constraint from `body`'s base to the world at the identity.
std::unique_ptr<btMultiBodyFixedConstraint> MakeDrive(physics::SolverChoice choice, btMultiBody* body) {
  btMatrix3x3 identity;
  identity.setIdentity();
  const btVector3 origin(0, 0, 0);
  if (choice == physics::SolverChoice::kBullet) {
    return std::make_unique<btMultiBodyFixedConstraint>(body, -1, static_cast<btRigidBody*>(nullptr), origin, origin,
                                                        identity, identity);
  }
  return std::make_unique<physics::DriveConstraint>(body, -1, origin, origin, identity, identity);
}

}  // namespace

struct World::Bodies {
  btDefaultCollisionConfiguration collision_configuration{SmallPools()};
  btCollisionDispatcher dispatcher{&collision_configuration};
  btHashedOverlappingPairCache pair_cache;
  btDbvtBroadphase broadphase{&pair_cache};
  physics::SolverChoice solver_choice;
  std::unique_ptr<btMultiBodyConstraintSolver> solver = MakeSolver(solver_choice);
  physics::MultiBodyWorldWithContactIslands world{&dispatcher, &broadphase, solver.get(), &collision_configuration};

  double room_length_m = 0.0;
  double room_width_m = 0.0;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBody>> multibodies;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<btMultiBody*> cubes;
  std::vector<bool> cube_removed;
  btMultiBody* robot = nullptr;
  std::unique_ptr<btMultiBodyFixedConstraint> drive;

  explicit Bodies(physics::SolverChoice choice) : solver_choice(choice) { broadphase.setVelocityPrediction(0); }

  ~Bodies() {
    if (drive) world.removeMultiBodyConstraint(drive.get());
    // Removing what a removed cube took out already is a no-op in Bullet.
    for (auto& collider : colliders) world.removeCollisionObject(collider.get());
    for (auto& body : multibodies) world.removeMultiBody(body.get());
  }

  template <typename Shape, typename... Args>
  Shape* MakeShape(Args&&... args) {
    auto shape = std::make_unique<Shape>(std::forward<Args>(args)...);
    Shape* raw = shape.get();
    raw->setMargin(kShapeMargin_m);
    shapes.push_back(std::move(shape));
    return raw;
  }

  // A compound of one child at `offset`, as pybullet wraps every URDF link's shapes; its inertia
  // is that of the compound's bounding box, margins included, as pybullet computes it.
  btCompoundShape* Compound(btCollisionShape* child, const btTransform& offset) {
    auto* compound = MakeShape<btCompoundShape>();
    compound->addChildShape(offset, child);
    return compound;
  }

  btMultiBodyLinkCollider* AddCollider(btMultiBody* body, int link, btCollisionShape* shape,
                                       const btTransform& transform, double friction, int tag) {
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body, link);
    collider->setCollisionShape(shape);
    collider->setWorldTransform(transform);
    collider->setFriction(friction);
    collider->setUserIndex(tag);
    const bool is_static = link < 0 && body->hasFixedBase();
    if (is_static) collider->setCollisionFlags(collider->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    int group = is_static ? btBroadphaseProxy::StaticFilter : btBroadphaseProxy::DefaultFilter;
    int mask =
        is_static ? btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter : btBroadphaseProxy::AllFilter;
    world.addCollisionObject(collider.get(), group, mask);
    btMultiBodyLinkCollider* raw = collider.get();
    colliders.push_back(std::move(collider));
    return raw;
  }

  // A body without links, as pybullet's createMultiBody makes it (mass 0: a fixed base).
  btMultiBody* AddSingleBody(btCollisionShape* shape, double mass_kg, const btVector3& inertia,
                             const btTransform& transform, double friction, int tag) {
    // A fixed base that may "sleep" is marked FIXED_BASE_MULTI_BODY, so that pairs of it and a
    // sleeping cube are skipped; it never moves either way.
    auto body =
        std::make_unique<btMultiBody>(0, mass_kg, inertia, /*fixedBase=*/mass_kg == 0, /*canSleep=*/mass_kg == 0);
    btMultiBody* raw = body.get();
    raw->setBaseWorldTransform(transform);
    raw->setBaseCollider(AddCollider(raw, -1, shape, transform, friction, tag));
    raw->finalizeMultiDof();
    world.addMultiBody(raw);
    multibodies.push_back(std::move(body));
    return raw;
  }

  static void SyncColliders(btMultiBody& body) {
    btAlignedObjectArray<btQuaternion> world_to_local;
    btAlignedObjectArray<btVector3> local_origin;
    body.forwardKinematics(world_to_local, local_origin);
    body.updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  }

  // pybullet's resetBasePositionAndOrientation, with the body at rest.
  void Teleport(btMultiBody& body, const btTransform& transform) {
    body.setBaseWorldTransform(transform);
    body.setBaseVel(btVector3(0, 0, 0));
    body.setBaseOmega(btVector3(0, 0, 0));
    SyncColliders(body);
    if (body.getBaseCollider() != nullptr) world.updateSingleAabb(body.getBaseCollider());
    for (int l = 0; l < body.getNumLinks(); ++l) world.updateSingleAabb(body.getLink(l).m_collider);
  }

  void AimDrive(const Pose2& target, double z_m, double max_force_N) {
    drive->setPivotInB(btVector3(target.x_m, target.y_m, z_m));
    drive->setFrameInB(YawBasis(target.heading_rad));
    drive->setMaxAppliedImpulse(max_force_N * kPhysicsTimeStep_s);
  }

  bool RobotTouches(int tag) const {
    const int num_manifolds = dispatcher.getNumManifolds();
    for (int m = 0; m < num_manifolds; ++m) {
      const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
      if (manifold->getNumContacts() == 0) continue;
      const int tag0 = manifold->getBody0()->getUserIndex(), tag1 = manifold->getBody1()->getUserIndex();
      if ((tag0 == kRobotTag && tag1 == tag) || (tag1 == kRobotTag && tag0 == tag)) return true;
    }
    return false;
  }
};

World::World(const RoomLayout& layout, physics::SolverChoice solver) : bodies_(std::make_unique<Bodies>(solver)) {
  ConfigureBulletOnce();
  Bodies& b = *bodies_;
  b.room_length_m = layout.room_length_m;
  b.room_width_m = layout.room_width_m;
  UsePybulletSolverSettings(b.world);
  b.world.setGravity(btVector3(0, 0, kGravity_mps2));
  const btVector3 no_inertia(0, 0, 0);

  // Created in the authors' order (plane, obstacles, receptacle, cubes, robot), which is the
  // order Bullet meets them in its broadphase and solver.
  const double floor_half_length = layout.room_length_m / 2 + kWallThickness_m;
  const double floor_half_width = layout.room_width_m / 2 + kWallThickness_m;
  b.AddSingleBody(b.MakeShape<btBoxShape>(btVector3(floor_half_length, floor_half_width, kFloorThickness_m / 2)), 0,
                  no_inertia, PlanarTransform(0, 0, -kFloorThickness_m / 2, 0), kFloorFriction, kFloorTag);

  for (const Obstacle& obstacle : layout.obstacles) {
    const btTransform transform =
        PlanarTransform(obstacle.pose.x_m, obstacle.pose.y_m, kWallHeight_m / 2, obstacle.pose.heading_rad);
    btCollisionShape* shape = nullptr;
    if (obstacle.kind == ObstacleKind::kCornerFillet) {
      // corner.obj: one convex hull per piece, in a compound.
      auto* compound = b.MakeShape<btCompoundShape>();
      for (const auto& triangle : CornerFilletTriangles()) {
        auto* prism = b.MakeShape<btConvexHullShape>();
        for (const Vec2& v : triangle) {
          prism->addPoint(btVector3(v.x_m, v.y_m, -kWallHeight_m / 2), false);
          prism->addPoint(btVector3(v.x_m, v.y_m, kWallHeight_m / 2), false);
        }
        prism->recalcLocalAabb();
        prism->optimizeConvexHull();
        btTransform identity;
        identity.setIdentity();
        compound->addChildShape(identity, prism);
      }
      shape = compound;
    } else {
      shape = b.MakeShape<btBoxShape>(btVector3(obstacle.length_m / 2, obstacle.width_m / 2, kWallHeight_m / 2));
    }
    b.AddSingleBody(shape, 0, no_inertia, transform, kBodyFriction, kObstacleTag);
  }

  // The authors' receptacle is a body too: 10 g, a box of no size (its margin is what collides),
  // no inertia, resting on the floor at the receptacle's centre. Cubes pushed over it meet it.
  b.AddSingleBody(b.MakeShape<btBoxShape>(btVector3(0, 0, 0)), kReceptacleMass_kg, no_inertia,
                  PlanarTransform(layout.receptacle_center_m.x_m, layout.receptacle_center_m.y_m, 0, 0), kBodyFriction,
                  0);

  auto* cube_shape = b.MakeShape<btBoxShape>(btVector3(kCubeWidth_m / 2, kCubeWidth_m / 2, kCubeWidth_m / 2));
  btVector3 cube_inertia;
  cube_shape->calculateLocalInertia(kCubeMass_kg, cube_inertia);
  for (const Pose2& start : layout.cube_starts) {
    btMultiBody* cube = b.AddSingleBody(cube_shape, kCubeMass_kg, cube_inertia,
                                        PlanarTransform(start.x_m, start.y_m, kCubeWidth_m / 2, start.heading_rad),
                                        kBodyFriction, kCubeTag);
    // The authors' bodies never sleep. Ours may, once truly at rest, which is where most of the
    // solver's work went (every resting cube's floor contacts, 50 iterations per physics step);
    // anything touching a sleeping cube wakes it before it moves.
    cube->setCanSleep(true);
    cube->setSleepThreshold(kCubeSleepMotion);
    cube->setSleepTimeout(kCubeSleepAfter_s);
    b.cubes.push_back(cube);
    b.cube_removed.push_back(false);
  }

  // The robot, as pybullet loads assets/robot.urdf: a base link (the box, 100 g) and a massless
  // link on a fixed joint (the cylinder, a 32-facet hull), origin on the floor.
  const Pose2& start = layout.robot_start;
  const btTransform start_transform = PlanarTransform(start.x_m, start.y_m, 0, start.heading_rad);
  btCompoundShape* base_shape =
      b.Compound(b.MakeShape<btBoxShape>(btVector3(kRobotBoxLength_m / 2, kRobotBoxWidth_m / 2, kRobotHeight_m / 2)),
                 PlanarTransform(kRobotBoxOffset_m, 0, kRobotHeight_m / 2, 0));
  auto* cylinder = b.MakeShape<btConvexHullShape>();
  for (int i = 0; i < kCylinderFacets; ++i) {
    const double angle = 2 * std::numbers::pi * i / kCylinderFacets;
    const double x = kRobotCylinderRadius_m * std::sin(angle), y = kRobotCylinderRadius_m * std::cos(angle);
    cylinder->addPoint(btVector3(x, y, kRobotHeight_m / 2), false);
    cylinder->addPoint(btVector3(x, y, -kRobotHeight_m / 2), false);
  }
  cylinder->recalcLocalAabb();
  cylinder->optimizeConvexHull();
  btCompoundShape* backpack_shape =
      b.Compound(cylinder, PlanarTransform(kRobotCylinderOffset_m, 0, kRobotHeight_m / 2, 0));
  btVector3 robot_inertia;
  base_shape->calculateLocalInertia(kRobotMass_kg, robot_inertia);
  auto robot = std::make_unique<btMultiBody>(1, kRobotMass_kg, robot_inertia, /*fixedBase=*/false, /*canSleep=*/false);
  b.robot = robot.get();
  b.robot->setupFixed(0, 0.0, btVector3(0, 0, 0), -1, btQuaternion::getIdentity(), btVector3(0, 0, 0),
                      btVector3(0, 0, 0));
  b.robot->setBaseCollider(b.AddCollider(b.robot, -1, base_shape, start_transform, kBodyFriction, kRobotTag));
  b.robot->getLink(0).m_collider = b.AddCollider(b.robot, 0, backpack_shape, start_transform, kBodyFriction, kRobotTag);
  b.robot->setHasSelfCollision(false);
  b.robot->finalizeMultiDof();
  b.robot->setBaseWorldTransform(start_transform);
  Bodies::SyncColliders(*b.robot);
  b.world.addMultiBody(b.robot);
  b.multibodies.push_back(std::move(robot));

  // The drive: a fixed constraint from the robot's base to the world.
  b.drive = MakeDrive(b.solver_choice, b.robot);
  b.world.addMultiBodyConstraint(b.drive.get());
  b.AimDrive(start, 0, kRobotDriveForce_N);
}

World::~World() = default;

void World::Step(const Pose2& robot_target, double max_force_N) {
  bodies_->AimDrive(robot_target, 0, max_force_N);
  StepWithDriveAsAimed();
}

void World::StepWithDriveAsAimed() {
  if (abandon_ != nullptr && abandon_->load(std::memory_order_relaxed)) {
    throw StepAbandonedError(
        "the simulation was asked to stop (server shutting down); the call was abandoned "
        "between two physics steps");
  }
  bodies_->world.stepSimulation(kPhysicsTimeStep_s, 0);
}

Pose2 World::RobotPose() const {
  const btTransform transform = bodies_->robot->getBaseWorldTransform();
  return Pose2{transform.getOrigin().x(), transform.getOrigin().y(), YawOf(transform.getRotation())};
}

double World::RobotHeight_m() const { return bodies_->robot->getBasePos().z(); }

void World::SetRobotPose(const Pose2& pose) {
  bodies_->Teleport(*bodies_->robot, PlanarTransform(pose.x_m, pose.y_m, 0, pose.heading_rad));
  bodies_->AimDrive(pose, 0, kRobotDriveForce_N);
}

int World::num_cubes() const { return static_cast<int>(bodies_->cubes.size()); }

bool World::CubeRemoved(int index) const {
  assert(index >= 0 && index < num_cubes());
  return bodies_->cube_removed[index];
}

BodyPose3 World::CubePose(int index) const {
  assert(index >= 0 && index < num_cubes());
  const btTransform transform = bodies_->cubes[index]->getBaseWorldTransform();
  return BodyPose3{Pose2{transform.getOrigin().x(), transform.getOrigin().y(), YawOf(transform.getRotation())},
                   transform.getOrigin().z()};
}

void World::SetCubePose(int index, const Pose2& pose) {
  assert(index >= 0 && index < num_cubes());
  Bodies& b = *bodies_;
  btMultiBody& cube = *b.cubes[index];
  if (b.cube_removed[index]) {
    b.world.addCollisionObject(cube.getBaseCollider(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    b.world.addMultiBody(&cube);
    b.cube_removed[index] = false;
  }
  b.Teleport(cube, PlanarTransform(pose.x_m, pose.y_m, kCubeWidth_m / 2, pose.heading_rad));
}

void World::RemoveCube(int index) {
  assert(index >= 0 && index < num_cubes());
  Bodies& b = *bodies_;
  if (b.cube_removed[index]) return;
  // The authors move a removed cube 1000 m below the floor, where it meets nothing again; taking
  // it out of the world is the same to every other body and costs nothing per step.
  b.world.removeCollisionObject(b.cubes[index]->getBaseCollider());
  b.world.removeMultiBody(b.cubes[index]);
  b.cube_removed[index] = true;
}

int World::CubesAwake() const {
  int awake = 0;
  for (std::size_t i = 0; i < bodies_->cubes.size(); ++i) {
    if (!bodies_->cube_removed[i] && bodies_->cubes[i]->isAwake()) ++awake;
  }
  return awake;
}

bool World::RobotTouchesObstacle() const { return bodies_->RobotTouches(kObstacleTag); }

int World::SettleUntilStill(int max_steps, Random& random) {
  Bodies& b = *bodies_;
  auto positions = [&] {
    std::vector<btVector3> result;
    for (std::size_t i = 0; i < b.cubes.size(); ++i) {
      if (!b.cube_removed[i]) result.push_back(b.cubes[i]->getBasePos());
    }
    result.push_back(b.robot->getBasePos());
    return result;
  };
  // Kick-start gravity with the drive as the last action left it.
  StepWithDriveAsAimed();
  StepWithDriveAsAimed();
  int steps = 0;
  std::vector<btVector3> previous;
  bool done = false;
  while (!done) {
    const std::vector<btVector3> current = positions();
    if (!previous.empty()) {
      done = true;
      for (std::size_t i = 0; done && i < current.size(); ++i) {
        // Bodies below the floor's top are falling out of the world and do not count.
        if (current[i].z() > 0 && current[i].distance(previous[i]) > kNotMovingThreshold_m) done = false;
      }
    }
    previous = current;
    StepWithDriveAsAimed();

    Pose2 hold = RobotPose();
    double hold_z_m = RobotHeight_m();
    if (std::abs(hold_z_m) > kRobotHeight_m / 4) {  // on top of a cube: pull it somewhere else
      done = false;
      hold.x_m = random.Uniform(-b.room_length_m / 2 + kRobotRadius_m, b.room_length_m / 2 - kRobotRadius_m);
      hold.y_m = random.Uniform(-b.room_width_m / 2 + kRobotRadius_m, b.room_width_m / 2 - kRobotRadius_m);
      hold_z_m = 0;
    }
    b.AimDrive(hold, hold_z_m, kRobotSettleForce_N);
    if (++steps > max_steps) break;
  }
  return steps + 2;
}

}  // namespace sam::sim
