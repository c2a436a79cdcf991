#include "server/sim/world.h"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/ConstraintSolver/btGeneric6DofSpring2Constraint.h>

#include <cassert>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

#include "server/sim/constants.h"
#include "server/sim/environment.h"

// Bullet's global sleep delay (seconds of rest before a body may sleep).
extern btScalar gDeactivationTime;

namespace sam::sim {
namespace {

constexpr double kShapeMargin_m = 0.001;
constexpr double kFloorThickness_m = 0.1;
constexpr double kTouchDistance_m = 0.0005;
constexpr int kCubeTag = 1;
constexpr int kObstacleTag = 2;
constexpr int kRobotTag = 3;

void ConfigureBulletOnce() {
  static std::once_flag once;
  std::call_once(once, [] { gDeactivationTime = 0.25; });
}

double YawOf(const btQuaternion& q) {
  // Only z rotations occur: the robot's roll and pitch are locked, and resting cubes stay flat.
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

// Bullet's default pools (4096 manifolds and algorithms) cost ~20 ms of page faults per world;
// a room has tens of bodies, and the pools fall back to the heap when full.
btDefaultCollisionConstructionInfo SmallPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 256;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 256;
  return info;
}

}  // namespace

struct World::Bodies {
  btDefaultCollisionConfiguration collision_configuration{SmallPools()};
  btCollisionDispatcher dispatcher{&collision_configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision_configuration};

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> static_bodies;
  std::vector<std::unique_ptr<btRigidBody>> cubes;
  std::vector<bool> cube_removed;
  std::unique_ptr<btRigidBody> robot;
  std::unique_ptr<btGeneric6DofSpring2Constraint> drive;
  btCollisionShape* cube_shape = nullptr;

  ~Bodies() {
    if (drive) world.removeConstraint(drive.get());
    if (robot) world.removeRigidBody(robot.get());
    for (std::size_t i = 0; i < cubes.size(); ++i) {
      if (!cube_removed[i]) world.removeRigidBody(cubes[i].get());
    }
    for (auto& body : static_bodies) world.removeRigidBody(body.get());
  }

  template <typename Shape, typename... Args>
  Shape* MakeShape(Args&&... args) {
    auto shape = std::make_unique<Shape>(std::forward<Args>(args)...);
    Shape* raw = shape.get();
    raw->setMargin(kShapeMargin_m);
    shapes.push_back(std::move(shape));
    return raw;
  }

  void AddStatic(btCollisionShape* shape, const btTransform& transform, int tag) {
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape);
    info.m_startWorldTransform = transform;
    info.m_friction = 0.5;
    auto body = std::make_unique<btRigidBody>(info);
    body->setUserIndex(tag);
    world.addRigidBody(body.get());
    static_bodies.push_back(std::move(body));
  }
};

World::World(const RoomLayout& layout) : bodies_(std::make_unique<Bodies>()) {
  ConfigureBulletOnce();
  Bodies& b = *bodies_;
  b.world.setGravity(btVector3(0, 0, kGravity_mps2));

  // Floor: a slab whose top is z = 0, under the room and the walls.
  const double floor_half_length = layout.room_length_m / 2 + kWallThickness_m;
  const double floor_half_width = layout.room_width_m / 2 + kWallThickness_m;
  b.AddStatic(b.MakeShape<btBoxShape>(btVector3(floor_half_length, floor_half_width, kFloorThickness_m / 2)),
              PlanarTransform(0, 0, -kFloorThickness_m / 2, 0), 0);

  // Static obstacles.
  for (const Obstacle& obstacle : layout.obstacles) {
    const btTransform transform =
        PlanarTransform(obstacle.pose.x_m, obstacle.pose.y_m, kWallHeight_m / 2, obstacle.pose.heading_rad);
    if (obstacle.kind == ObstacleKind::kCornerFillet) {
      auto* compound = b.MakeShape<btCompoundShape>();
      for (const auto& triangle : CornerFilletTriangles()) {
        auto* prism = b.MakeShape<btConvexHullShape>();
        for (const Vec2& v : triangle) {
          prism->addPoint(btVector3(v.x_m, v.y_m, -kWallHeight_m / 2), false);
          prism->addPoint(btVector3(v.x_m, v.y_m, kWallHeight_m / 2), false);
        }
        prism->recalcLocalAabb();
        btTransform identity;
        identity.setIdentity();
        compound->addChildShape(identity, prism);
      }
      b.AddStatic(compound, transform, kObstacleTag);
    } else {
      b.AddStatic(b.MakeShape<btBoxShape>(btVector3(obstacle.length_m / 2, obstacle.width_m / 2, kWallHeight_m / 2)),
                  transform, kObstacleTag);
    }
  }

  // Cubes.
  b.cube_shape = b.MakeShape<btBoxShape>(btVector3(kCubeWidth_m / 2, kCubeWidth_m / 2, kCubeWidth_m / 2));
  btVector3 cube_inertia;
  b.cube_shape->calculateLocalInertia(kCubeMass_kg, cube_inertia);
  for (const Pose2& start : layout.cube_starts) {
    btRigidBody::btRigidBodyConstructionInfo info(kCubeMass_kg, nullptr, b.cube_shape, cube_inertia);
    info.m_startWorldTransform = PlanarTransform(start.x_m, start.y_m, kCubeWidth_m / 2, start.heading_rad);
    info.m_friction = 0.5;
    auto cube = std::make_unique<btRigidBody>(info);
    cube->setUserIndex(kCubeTag);
    cube->setSleepingThresholds(0.01, 0.05);
    b.world.addRigidBody(cube.get());
    b.cubes.push_back(std::move(cube));
    b.cube_removed.push_back(false);
  }

  // Robot: the base box ahead of the origin and the cylinder behind it, origin on the floor.
  auto* robot_shape = b.MakeShape<btCompoundShape>();
  robot_shape->addChildShape(PlanarTransform(kRobotBoxOffset_m, 0, kRobotHeight_m / 2, 0),
                             b.MakeShape<btBoxShape>(btVector3(kRobotBoxLength_m / 2, kRobotBoxWidth_m / 2, kRobotHeight_m / 2)));
  robot_shape->addChildShape(PlanarTransform(kRobotCylinderOffset_m, 0, kRobotHeight_m / 2, 0),
                             b.MakeShape<btCylinderShapeZ>(btVector3(kRobotCylinderRadius_m, kRobotCylinderRadius_m, kRobotHeight_m / 2)));
  btVector3 robot_inertia;
  robot_shape->calculateLocalInertia(kRobotMass_kg, robot_inertia);
  const Pose2& start = layout.robot_start;
  btRigidBody::btRigidBodyConstructionInfo robot_info(kRobotMass_kg, nullptr, robot_shape, robot_inertia);
  robot_info.m_startWorldTransform = PlanarTransform(start.x_m, start.y_m, 0, start.heading_rad);
  robot_info.m_friction = 0.5;
  b.robot = std::make_unique<btRigidBody>(robot_info);
  b.robot->setUserIndex(kRobotTag);
  b.robot->setActivationState(DISABLE_DEACTIVATION);
  b.world.addRigidBody(b.robot.get());

  // The drive: x, y and yaw are servoed by force-limited motors; z, roll and pitch are held.
  btTransform identity;
  identity.setIdentity();
  b.drive = std::make_unique<btGeneric6DofSpring2Constraint>(btTypedConstraint::getFixedBody(), *b.robot, identity,
                                                              identity, RO_XYZ);
  b.drive->setLinearLowerLimit(btVector3(1, 1, 0));
  b.drive->setLinearUpperLimit(btVector3(-1, -1, 0));
  b.drive->setAngularLowerLimit(btVector3(0, 0, 1));
  b.drive->setAngularUpperLimit(btVector3(0, 0, -1));
  for (int axis : {0, 1, 5}) b.drive->enableMotor(axis, true);
  b.world.addConstraint(b.drive.get(), /*disableCollisionsBetweenLinkedBodies=*/true);
  Step(start, kRobotSettleForce_N);
}

World::~World() = default;

void World::Step(const Pose2& robot_target, double max_force_N) {
  if (abandon_ != nullptr && abandon_->load(std::memory_order_relaxed)) {
    throw StepAbandonedError("the simulation was asked to stop (server shutting down); the call was abandoned "
                             "between two physics steps");
  }
  Bodies& b = *bodies_;
  const Pose2 current = RobotPose();
  const double inverse_dt = 1.0 / kPhysicsTimeStep_s;
  // The motors drive frame A (the world) relative to frame B (the robot), hence the signs.
  b.drive->setTargetVelocity(0, -(robot_target.x_m - current.x_m) * inverse_dt);
  b.drive->setTargetVelocity(1, -(robot_target.y_m - current.y_m) * inverse_dt);
  b.drive->setTargetVelocity(5, -HeadingDifference(current.heading_rad, robot_target.heading_rad) * inverse_dt);
  for (int axis : {0, 1, 5}) b.drive->setMaxMotorForce(axis, max_force_N);
  b.world.stepSimulation(kPhysicsTimeStep_s, 0);
}

Pose2 World::RobotPose() const {
  const btTransform& transform = bodies_->robot->getWorldTransform();
  return Pose2{transform.getOrigin().x(), transform.getOrigin().y(), YawOf(transform.getRotation())};
}

void World::SetRobotPose(const Pose2& pose) {
  btRigidBody& robot = *bodies_->robot;
  robot.setWorldTransform(PlanarTransform(pose.x_m, pose.y_m, 0, pose.heading_rad));
  robot.setInterpolationWorldTransform(robot.getWorldTransform());
  robot.setLinearVelocity(btVector3(0, 0, 0));
  robot.setAngularVelocity(btVector3(0, 0, 0));
  if (robot.getMotionState() == nullptr) bodies_->world.updateSingleAabb(&robot);
}

int World::num_cubes() const { return static_cast<int>(bodies_->cubes.size()); }

bool World::CubeRemoved(int index) const {
  assert(index >= 0 && index < num_cubes());
  return bodies_->cube_removed[index];
}

BodyPose3 World::CubePose(int index) const {
  assert(index >= 0 && index < num_cubes());
  const btTransform& transform = bodies_->cubes[index]->getWorldTransform();
  return BodyPose3{Pose2{transform.getOrigin().x(), transform.getOrigin().y(), YawOf(transform.getRotation())},
                   transform.getOrigin().z()};
}

void World::SetCubePose(int index, const Pose2& pose) {
  assert(index >= 0 && index < num_cubes());
  Bodies& b = *bodies_;
  btRigidBody& cube = *b.cubes[index];
  if (b.cube_removed[index]) {
    b.world.addRigidBody(&cube);
    b.cube_removed[index] = false;
  }
  cube.setWorldTransform(PlanarTransform(pose.x_m, pose.y_m, kCubeWidth_m / 2, pose.heading_rad));
  cube.setInterpolationWorldTransform(cube.getWorldTransform());
  cube.setLinearVelocity(btVector3(0, 0, 0));
  cube.setAngularVelocity(btVector3(0, 0, 0));
  cube.activate(true);
  b.world.updateSingleAabb(&cube);
}

void World::RemoveCube(int index) {
  assert(index >= 0 && index < num_cubes());
  Bodies& b = *bodies_;
  if (b.cube_removed[index]) return;
  b.world.removeRigidBody(b.cubes[index].get());
  b.cube_removed[index] = true;
}

bool World::RobotTouchesObstacle() const {
  const Bodies& b = *bodies_;
  const btCollisionObject* robot = b.robot.get();
  const int num_manifolds = b.dispatcher.getNumManifolds();
  for (int m = 0; m < num_manifolds; ++m) {
    const btPersistentManifold* manifold = b.dispatcher.getManifoldByIndexInternal(m);
    const btCollisionObject* other = nullptr;
    if (manifold->getBody0() == robot) other = manifold->getBody1();
    if (manifold->getBody1() == robot) other = manifold->getBody0();
    if (other == nullptr || other->getUserIndex() != kObstacleTag) continue;
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      if (manifold->getContactPoint(c).getDistance() < kTouchDistance_m) return true;
    }
  }
  return false;
}

int World::SettleUntilStill(int max_steps) {
  Bodies& b = *bodies_;
  const Pose2 hold = RobotPose();
  int steps = 0;
  // Kick-start gravity, then step until no body moved more than the threshold in one step.
  for (; steps < 2; ++steps) Step(hold, kRobotSettleForce_N);
  std::vector<btVector3> previous;
  auto positions = [&] {
    std::vector<btVector3> result;
    result.push_back(b.robot->getWorldTransform().getOrigin());
    for (std::size_t i = 0; i < b.cubes.size(); ++i) {
      if (!b.cube_removed[i]) result.push_back(b.cubes[i]->getWorldTransform().getOrigin());
    }
    return result;
  };
  previous = positions();
  while (steps < max_steps) {
    Step(hold, kRobotSettleForce_N);
    ++steps;
    const std::vector<btVector3> current = positions();
    bool still = current.size() == previous.size();
    for (std::size_t i = 0; still && i < current.size(); ++i) {
      still = current[i].distance(previous[i]) <= kNotMovingThreshold_m;
    }
    if (still) break;
    previous = current;
  }
  return steps;
}

}  // namespace sam::sim
