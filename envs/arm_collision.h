// Collision checking of robot arms sharing a workspace with static boxes (FCL): each link's
// collision shapes become FCL objects (URDF primitives as FCL shapes, meshes as OBBRSS BVH
// models, the geometry shared by every arm); a check poses every link by forward kinematics,
// then tests only the pairs whose bounding boxes overlap (the broad phase): links of different
// arms, and links against the boxes. Links of one arm are never tested against each other.
// One ArmCollision per thread: checking moves its objects.
#pragma once

#include <memory>
#include <vector>

#include "envs/robot.h"

namespace camx {

struct ArmBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero(), half = Eigen::Vector3d::Zero();
};

class ArmCollision {
 public:
  ArmCollision(std::shared_ptr<const Robot> robot, std::vector<Eigen::Isometry3d> bases,
               std::vector<ArmBox> boxes);
  ~ArmCollision();
  ArmCollision(ArmCollision&&) noexcept;
  ArmCollision& operator=(ArmCollision&&) noexcept;

  // arms[k] (an index into the bases) at angles q + k * dof => collide[k]: touches another
  // listed arm or a box
  void check(const int* arms, int n, const double* q, uint8_t* collide);
  // arms[k] at angles q (as check) => gap (n x (n + 1), row-major): gap[k][m] the distance between
  // the shapes of arms k and m (0 when they touch; the diagonal 0), gap[k][n] the distance from
  // arm k to the nearest box (infinity without boxes). Every pair of shapes is measured (no
  // broad phase): for analysis, not for rollouts
  void clearance(const int* arms, int n, const double* q, double* gap);
  // after a check: pairs that passed the broad phase, and narrow-phase contacts found
  int64_t narrow_tests() const { return narrow_; }

  const Robot& robot() const { return *robot_; }
  const std::vector<Eigen::Isometry3d>& bases() const { return bases_; }
  const std::vector<ArmBox>& boxes() const { return boxes_; }

 private:
  struct Impl;
  // poses every part of arms[k] at angles q, with the broad phase's boxes
  void pose(const int* arms, int n, const double* q);
  std::shared_ptr<const Robot> robot_;
  std::vector<Eigen::Isometry3d> bases_;
  std::vector<ArmBox> boxes_;
  std::unique_ptr<Impl> impl_;
  int64_t narrow_ = 0;
};

}  // namespace camx
