#include "core/policy/orca_lp.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

namespace camx {
namespace {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

template <int D>
Vec<D> random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Vec<D> v;
  for (int k = 0; k < D; ++k) v[k] = g(rng);
  return v.normalized();
}

// constraints through random points of the ball of radius 1.2 R with random normals
template <int D>
std::vector<HalfSpace<D>> random_constraints(std::mt19937_64& rng, int n, double R) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<HalfSpace<D>> c(n);
  for (auto& h : c) {
    h.normal = random_unit<D>(rng);
    h.point = random_unit<D>(rng) * 1.2 * R * std::pow(u(rng), 1.0 / D);
  }
  return c;
}

template <int D>
bool feasible(const std::vector<HalfSpace<D>>& c, double R, const Vec<D>& v) {
  return v.norm() <= R * (1 + 1e-9) + 1e-12 && largest_violation<D>(c, v) <= 1e-9;
}

// the closest point to p of the line {x : a . x = s, b . x = t} (2-D: their meeting point)
template <int D>
bool pair_point(const HalfSpace<D>& a, const HalfSpace<D>& b, const Vec<D>& p, Vec<D>& out) {
  Eigen::Matrix<double, 2, D> M;
  M.row(0) = a.normal.transpose();
  M.row(1) = b.normal.transpose();
  const Eigen::Vector2d rhs(a.normal.dot(a.point), b.normal.dot(b.point));
  const Eigen::Matrix2d G = M * M.transpose();
  if (std::abs(G.determinant()) < 1e-12) return false;
  // p + M^T lambda on both planes
  out = p + M.transpose() * G.inverse() * (rhs - M * p);
  return true;
}

// Brute force: the optimum of min |v - pref| over the disc/ball and the constraints lies at a
// point where some set of them is active; every such point is listed and the feasible closest
// kept. Returns false when none is feasible.
template <int D>
bool brute_force(const std::vector<HalfSpace<D>>& c, double R, const Vec<D>& pref, Vec<D>& best) {
  std::vector<Vec<D>> pts;
  pts.push_back(pref);
  pts.push_back(pref.normalized() * R);
  const int n = static_cast<int>(c.size());
  auto sphere_points_on_line = [&](const Vec<D>& q, const Vec<D>& d) {
    // q + t d with |q + t d| = R (d unit)
    const double b = q.dot(d), disc = b * b - (q.squaredNorm() - R * R);
    if (disc < 0) return;
    pts.push_back(q + (-b + std::sqrt(disc)) * d);
    pts.push_back(q + (-b - std::sqrt(disc)) * d);
  };
  for (int i = 0; i < n; ++i) {
    const Vec<D>& m = c[i].normal;
    const double dist = m.dot(c[i].point);
    pts.push_back(pref + (dist - m.dot(pref)) * m);  // projection on the boundary
    if constexpr (D == 2) {
      sphere_points_on_line(dist * m, Vec<2>(m.y(), -m.x()));
    } else {
      // the circle where the plane meets the sphere: its point closest to pref
      const double rsq = R * R - dist * dist;
      if (rsq >= 0) {
        const Vec<3> center = dist * m, in = pref - m.dot(pref) * m;
        const Vec<3> dir = in.squaredNorm() > 1e-20 ? Vec<3>(in.normalized())
                                                    : Vec<3>(m.unitOrthogonal());
        pts.push_back(center + std::sqrt(rsq) * dir);
      }
    }
    for (int j = i + 1; j < n; ++j) {
      Vec<D> q;
      if (!pair_point<D>(c[i], c[j], pref, q)) continue;
      pts.push_back(q);
      if constexpr (D == 3) {
        const Vec<3> d = c[i].normal.cross(c[j].normal).normalized();
        sphere_points_on_line(q, d);
        for (int k = j + 1; k < n; ++k) {
          Eigen::Matrix3d M;
          M << c[i].normal.transpose(), c[j].normal.transpose(), c[k].normal.transpose();
          if (std::abs(M.determinant()) < 1e-9) continue;
          const Eigen::Vector3d rhs(c[i].normal.dot(c[i].point), c[j].normal.dot(c[j].point),
                                    c[k].normal.dot(c[k].point));
          pts.push_back(M.inverse() * rhs);
        }
      }
    }
  }
  double d2 = std::numeric_limits<double>::infinity();
  for (const Vec<D>& p : pts)
    if (feasible<D>(c, R, p) && (p - pref).squaredNorm() < d2) {
      d2 = (p - pref).squaredNorm();
      best = p;
    }
  return std::isfinite(d2);
}

template <int D>
void expect_matches_brute_force(int sets, int max_constraints, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> count(0, max_constraints);
  int feasible_sets = 0, infeasible_sets = 0;
  for (int s = 0; s < sets; ++s) {
    const double R = 0.5 + (s % 5) * 0.25;
    const auto c = random_constraints<D>(rng, count(rng), R);
    const Vec<D> pref = random_unit<D>(rng) * R * 1.5 * (s % 3) / 2.0;
    Vec<D> best;
    const bool exists = brute_force<D>(c, R, pref, best);
    const OrcaSolution<D> got = solve_orca<D>(c, 0, R, pref);
    ASSERT_EQ(got.feasible, exists) << "set " << s << " of " << c.size() << " constraints";
    if (!exists) {
      ++infeasible_sets;
      continue;
    }
    ++feasible_sets;
    EXPECT_TRUE(feasible<D>(c, R, got.velocity)) << "set " << s;
    EXPECT_NEAR((got.velocity - pref).norm(), (best - pref).norm(), 1e-7) << "set " << s;
    EXPECT_NEAR((got.velocity - best).norm(), 0.0, 1e-5) << "set " << s;  // the optimum is unique
    EXPECT_LE(got.violation, 1e-12);
  }
  // the sets cover both cases
  EXPECT_GT(feasible_sets, sets / 5);
  EXPECT_GT(infeasible_sets, sets / 20);
}

TEST(OrcaProgram, TwoDimensionalMatchesBruteForce) { expect_matches_brute_force<2>(3000, 9, 1); }

TEST(OrcaProgram, ThreeDimensionalMatchesBruteForce) { expect_matches_brute_force<3>(2000, 8, 2); }

// the least largest violation over a grid of the disc/ball (violations are 1-Lipschitz in v,
// so the grid's best is within its spacing's half-diagonal of the true least)
template <int D>
double grid_least_violation(const std::vector<HalfSpace<D>>& c, double R, int steps,
                            double& spacing) {
  spacing = 2 * R / steps;
  double best = std::numeric_limits<double>::infinity();
  Vec<D> v;
  const int total = static_cast<int>(std::pow(steps + 1, D));
  for (int k = 0; k < total; ++k) {
    int r = k;
    for (int d = 0; d < D; ++d) {
      v[d] = -R + spacing * (r % (steps + 1));
      r /= steps + 1;
    }
    if (v.norm() > R) continue;
    best = std::min(best, largest_violation<D>(c, v));
  }
  return best;
}

template <int D>
void expect_least_violation(int sets, int steps, uint64_t seed) {
  std::mt19937_64 rng(seed);
  int checked = 0;
  for (int s = 0; s < sets && checked < sets / 4; ++s) {
    const double R = 1.0;
    // many constraints through points near the ball's edge: often no common velocity
    const auto c = random_constraints<D>(rng, 6 + s % 5, R);
    const OrcaSolution<D> got = solve_orca<D>(c, 0, R, random_unit<D>(rng) * 0.5);
    if (got.feasible) continue;
    ++checked;
    double spacing;
    const double grid = grid_least_violation<D>(c, R, steps, spacing);
    const double slack = spacing * std::sqrt(D) / 2 + 1e-9;
    EXPECT_LE(got.velocity.norm(), R + 1e-9);
    EXPECT_GT(got.violation, 0.0);
    EXPECT_LE(got.violation, grid + 1e-9) << "set " << s;  // no grid point does better
    EXPECT_GE(got.violation, grid - slack) << "set " << s;
  }
  EXPECT_GE(checked, sets / 8);
}

TEST(OrcaProgram, InfeasibleTwoDimensionalSetsGetTheLeastLargestViolation) {
  expect_least_violation<2>(400, 400, 3);
}

TEST(OrcaProgram, InfeasibleThreeDimensionalSetsGetTheLeastLargestViolation) {
  expect_least_violation<3>(120, 60, 4);
}

// two opposite half-planes 0.4 apart: the velocity halfway violates each by 0.2
TEST(OrcaProgram, OppositeHalfPlanesMeetHalfway) {
  std::vector<HalfPlane> c(2);
  c[0] = {Vec<2>(0.2, 0), Vec<2>(1, 0)};    // vx >= 0.2
  c[1] = {Vec<2>(-0.2, 0), Vec<2>(-1, 0)};  // vx <= -0.2
  const OrcaSolution<2> got = solve_orca<2>(c, 0, 1.0, Vec<2>(0.5, 0.5));
  EXPECT_FALSE(got.feasible);
  EXPECT_NEAR(got.velocity.x(), 0.0, 1e-12);
  EXPECT_NEAR(got.violation, 0.2, 1e-12);
}

// an obstacle's constraint (hard) holds exactly while the agents' are violated
TEST(OrcaProgram, HardConstraintsHoldInTheFallback) {
  std::vector<HalfPlane> c(3);
  c[0] = {Vec<2>(0.3, 0), Vec<2>(1, 0)};     // obstacle: vx >= 0.3
  c[1] = {Vec<2>(-0.1, 0), Vec<2>(-1, 0)};   // agent: vx <= -0.1
  c[2] = {Vec<2>(0, -0.2), Vec<2>(0, -1)};   // agent: vy <= -0.2
  const OrcaSolution<2> got = solve_orca<2>(c, 1, 1.0, Vec<2>(0, 0.5));
  EXPECT_FALSE(got.feasible);
  EXPECT_GE(got.velocity.x(), 0.3 - 1e-12);
  // the least largest violation of the agents' with vx >= 0.3: vx = 0.3 (0.4 for c[1]), c[2]
  // met
  EXPECT_NEAR(got.velocity.x(), 0.3, 1e-9);
  EXPECT_NEAR(largest_violation<2>(c, got.velocity, 1), 0.4, 1e-9);
  EXPECT_LE(got.velocity.y(), -0.2 + 0.4 + 1e-9);
}

}  // namespace
}  // namespace camx
