#include "server/sim/physics/contact_islands.h"

#include <gtest/gtest.h>

#include "tests/server/sim/physics/bullet_test_scene.h"

namespace sam::sim::physics {
namespace {

constexpr double kCubeHalfWidth_m = 0.022;

// A cube that may sleep (as a room's cubes may) resting on the floor `gap_m` from a cube that
// never sleeps (as the robot never does); returns whether the first's island was put to sleep
// within 0.5 s (the body's own isAwake says only that it has stopped moving).
template <typename DynamicsWorld>
bool RestingCubeSleeps(double gap_m) {
  BulletTestScene<btMultiBodyConstraintSolver, DynamicsWorld> scene;
  scene.AddFloor();
  const btVector3 half_extents(kCubeHalfWidth_m, kCubeHalfWidth_m, kCubeHalfWidth_m);
  btMultiBody* sleeper = scene.AddBox(half_extents, 0.01, btVector3(0, 0, kCubeHalfWidth_m), 0.5);
  sleeper->setCanSleep(true);
  sleeper->setSleepThreshold(1e-4);
  sleeper->setSleepTimeout(0.1);
  scene.AddBox(half_extents, 0.01, btVector3(2 * kCubeHalfWidth_m + gap_m, 0, kCubeHalfWidth_m), 0.5);
  for (int step = 0; step < 120; ++step) scene.Step();
  return sleeper->getBaseCollider()->getActivationState() == ISLAND_SLEEPING;
}

// 3 cm apart, the cubes' bounding boxes (padded by Bullet's 2 cm contact threshold) overlap, but
// no contact point is made (only within 2 cm).
constexpr double kApartWithOverlappingBounds_m = 0.03;

TEST(ContactIslands, ACubeSleepsBesideAnAwakeBodyItDoesNotTouch) {
  EXPECT_TRUE(RestingCubeSleeps<MultiBodyWorldWithContactIslands>(kApartWithOverlappingBounds_m));
}

TEST(ContactIslands, BulletsIslandsKeepThatCubeAwake) {
  // Bullet joins the two cubes' islands over their overlapping bounding boxes.
  EXPECT_FALSE(RestingCubeSleeps<btMultiBodyDynamicsWorld>(kApartWithOverlappingBounds_m));
}

TEST(ContactIslands, ACubeTouchingAnAwakeBodyStaysAwake) {
  EXPECT_FALSE(RestingCubeSleeps<MultiBodyWorldWithContactIslands>(0.0));
}

TEST(ContactIslands, ACubeAloneSleepsInEitherWorld) {
  EXPECT_TRUE(RestingCubeSleeps<MultiBodyWorldWithContactIslands>(0.5));
  EXPECT_TRUE(RestingCubeSleeps<btMultiBodyDynamicsWorld>(0.5));
}

}  // namespace
}  // namespace sam::sim::physics
