// The linear programs of Optimal Reciprocal Collision Avoidance (van den Berg, Guy, Lin and
// Manocha, "Reciprocal n-body collision avoidance", 2011): the velocity closest to a preferred
// one inside a disc (2-D) or a ball (3-D) of the largest speed and in every ORCA half-plane
// (half-space), solved incrementally in the constraints' order (Seidel's method: each violated
// constraint re-solves the program on its boundary); and, when no velocity satisfies them all,
// the velocity of the least largest violation, the first `hard` constraints (obstacles) kept
// exact as the paper prescribes.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace camx {

// {v : normal . (v - point) >= 0}, normal of unit length
template <int D>
struct HalfSpace {
  Eigen::Matrix<double, D, 1> point, normal;
};
using HalfPlane = HalfSpace<2>;
using HalfSpace3 = HalfSpace<3>;

template <int D>
struct OrcaSolution {
  Eigen::Matrix<double, D, 1> velocity;
  bool feasible = true;   // every constraint holds (else: the largest violation is least)
  double violation = 0;   // the largest violation, max_k -normal_k . (v - point_k), at least 0
};

// the velocity within max_speed of the origin closest to preferred that satisfies every
// constraint, or, when none does, the one that minimises the largest violation of constraints
// hard .. n - 1 while satisfying 0 .. hard - 1 where they can be
template <int D>
OrcaSolution<D> solve_orca(const std::vector<HalfSpace<D>>& constraints, int hard,
                           double max_speed, const Eigen::Matrix<double, D, 1>& preferred);

// the largest violation of a set of constraints at v (0 when all hold)
template <int D>
double largest_violation(const std::vector<HalfSpace<D>>& constraints,
                         const Eigen::Matrix<double, D, 1>& v, int from = 0);

}  // namespace camx
