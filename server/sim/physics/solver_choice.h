// Which code solves a world's physics steps: this folder's extensions of Bullet, with their own
// arithmetic or with Bullet's, or stock Bullet.
#pragma once

namespace sam::sim::physics {

enum class SolverChoice {
  // MultiBodyRowSolver, its friction cone clipped by sum / magnitude, and the drive's rows from
  // DriveConstraint: what every environment uses.
  kExtensions,
  // The same code with Bullet's arithmetic (the friction cone clipped by sin and cos of atan2):
  // the records of stock Bullet, bit for bit.
  kExtensionsWithBulletArithmetic,
  // Stock Bullet: btMultiBodyConstraintSolver and a btMultiBodyFixedConstraint drive.
  kBullet,
};

}  // namespace sam::sim::physics
