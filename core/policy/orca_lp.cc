#include "core/policy/orca_lp.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace camx {

namespace {

constexpr double kEps = 1e-12;

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

// a direction along the boundary line of a 2-D half-plane
Vec<2> along(const Vec<2>& normal) { return Vec<2>(normal.y(), -normal.x()); }

// The program on the line q0 + t d (d of unit length) within the ball: the constraints
// 0 .. count - 1 bound t; the point closest to pref (or, with direction, the farthest along
// pref) => out. False when no point of the line satisfies them.
template <int D>
bool on_line(const std::vector<HalfSpace<D>>& c, int count, const Vec<D>& q0, const Vec<D>& d,
             double R, const Vec<D>& pref, bool direction, Vec<D>& out) {
  const double dot = q0.dot(d), disc = dot * dot + R * R - q0.squaredNorm();
  if (disc < 0) return false;  // the line misses the ball
  double lo = -dot - std::sqrt(disc), hi = -dot + std::sqrt(disc);
  for (int k = 0; k < count; ++k) {
    // normal . (q0 + t d - point) >= 0  <=>  t den >= num
    const double den = c[k].normal.dot(d), num = c[k].normal.dot(c[k].point - q0);
    if (std::abs(den) <= kEps) {
      if (num > 0) return false;  // parallel and outside
      continue;
    }
    if (den > 0)
      lo = std::max(lo, num / den);
    else
      hi = std::min(hi, num / den);
    if (lo > hi) return false;
  }
  const double t = direction ? (pref.dot(d) > 0 ? hi : lo) : std::clamp(d.dot(pref - q0), lo, hi);
  out = q0 + t * d;
  return true;
}

// the start of an incremental program: pref inside the ball (with direction: the ball's point
// farthest along pref, a unit vector)
template <int D>
Vec<D> ball_start(double R, const Vec<D>& pref, bool direction) {
  if (direction) return pref * R;
  return pref.squaredNorm() > R * R ? Vec<D>(pref.normalized() * R) : pref;
}

template <int D>
bool violated(const HalfSpace<D>& h, const Vec<D>& v) {
  return h.normal.dot(v - h.point) < 0;
}

// The 3-D program on constraint i's plane within the ball, constraints 0 .. i - 1 holding.
bool on_plane(const std::vector<HalfSpace<3>>& c, int i, double R, const Vec<3>& pref,
              bool direction, Vec<3>& out) {
  const Vec<3>& n = c[i].normal;
  const double dist = n.dot(c[i].point), rsq = R * R - dist * dist;
  if (rsq < 0) return false;  // the plane misses the ball
  const Vec<3> center = dist * n;
  if (direction) {
    const Vec<3> po = pref - pref.dot(n) * n;
    out = po.squaredNorm() <= kEps ? center : Vec<3>(center + std::sqrt(rsq) * po.normalized());
  } else {
    const Vec<3> po = pref + (c[i].point - pref).dot(n) * n;
    out = po.squaredNorm() > R * R ? Vec<3>(center + std::sqrt(rsq) * (po - center).normalized())
                                   : po;
  }
  for (int j = 0; j < i; ++j) {
    if (!violated(c[j], out)) continue;
    const Vec<3> cross = c[j].normal.cross(n);
    if (cross.squaredNorm() <= kEps) return false;  // parallel: j fails on all of plane i
    // the line where planes i and j meet
    const Vec<3> in_plane = cross.cross(n);
    const Vec<3> q0 =
        c[i].point + ((c[j].point - c[i].point).dot(c[j].normal) / in_plane.dot(c[j].normal)) *
                         in_plane;
    if (!on_line(c, j, q0, Vec<3>(cross.normalized()), R, pref, direction, out)) return false;
  }
  return true;
}

// The incremental program over every constraint => out; the index of the first constraint
// that cannot be met (c.size() when all are).
template <int D>
int program(const std::vector<HalfSpace<D>>& c, double R, const Vec<D>& pref, bool direction,
            Vec<D>& out) {
  out = ball_start<D>(R, pref, direction);
  for (size_t i = 0; i < c.size(); ++i) {
    if (!violated(c[i], out)) continue;
    const Vec<D> saved = out;
    bool ok;
    if constexpr (D == 2)
      ok = on_line<2>(c, static_cast<int>(i), c[i].point, along(c[i].normal), R, pref, direction,
                      out);
    else
      ok = on_plane(c, static_cast<int>(i), R, pref, direction, out);
    if (!ok) {
      out = saved;
      return static_cast<int>(i);
    }
  }
  return static_cast<int>(c.size());
}

// a point where the boundaries of constraints i and j meet (they are not parallel)
Vec<2> meeting_point(const HalfSpace<2>& i, const HalfSpace<2>& j) {
  const Vec<2> d = along(i.normal);
  return i.point + (j.normal.dot(j.point - i.point) / j.normal.dot(d)) * d;
}
Vec<3> meeting_point(const HalfSpace<3>& i, const HalfSpace<3>& j) {
  const Vec<3> in_plane = j.normal.cross(i.normal).cross(i.normal);
  return i.point + ((j.point - i.point).dot(j.normal) / in_plane.dot(j.normal)) * in_plane;
}

bool parallel(const Vec<2>& a, const Vec<2>& b) {
  return std::abs(a.x() * b.y() - a.y() * b.x()) <= kEps;
}
bool parallel(const Vec<3>& a, const Vec<3>& b) { return a.cross(b).squaredNorm() <= kEps; }

// The infeasible case: the velocity that minimises the largest violation of constraints
// hard .. n - 1, the first `hard` kept exact, from the program's result `out` and its failing
// constraint `begin` on. For each constraint i violated more than the largest so far, the
// program over the half-spaces where constraint j (< i) is violated no more than i, maximising
// along i's normal, gives the least violation of i that keeps every earlier one at most it.
template <int D>
void least_violation(const std::vector<HalfSpace<D>>& c, int hard, int begin, double R,
                     Vec<D>& out) {
  double worst = 0;
  for (size_t i = begin; i < c.size(); ++i) {
    if (-c[i].normal.dot(out - c[i].point) <= worst) continue;
    std::vector<HalfSpace<D>> level(c.begin(), c.begin() + std::min<size_t>(hard, i));
    for (size_t j = hard; j < i; ++j) {
      HalfSpace<D> h;
      if (parallel(c[i].normal, c[j].normal)) {
        if (c[i].normal.dot(c[j].normal) > 0) continue;  // the same direction: j never binds
        h.point = 0.5 * (c[i].point + c[j].point);
      } else {
        h.point = meeting_point(c[i], c[j]);
      }
      h.normal = (c[j].normal - c[i].normal).normalized();
      level.push_back(h);
    }
    const Vec<D> saved = out;
    // (only rounding can make this program fail: keep the previous point then)
    if (program<D>(level, R, c[i].normal, true, out) < static_cast<int>(level.size())) out = saved;
    worst = std::max(worst, -c[i].normal.dot(out - c[i].point));
  }
}

}  // namespace

template <int D>
double largest_violation(const std::vector<HalfSpace<D>>& constraints, const Vec<D>& v, int from) {
  double worst = 0;
  for (size_t k = from; k < constraints.size(); ++k)
    worst = std::max(worst, -constraints[k].normal.dot(v - constraints[k].point));
  return worst;
}

template <int D>
OrcaSolution<D> solve_orca(const std::vector<HalfSpace<D>>& constraints, int hard,
                           double max_speed, const Vec<D>& preferred) {
  OrcaSolution<D> s;
  const int fail = program<D>(constraints, max_speed, preferred, false, s.velocity);
  if (fail < static_cast<int>(constraints.size())) {
    s.feasible = false;
    least_violation<D>(constraints, std::min(hard, fail), fail, max_speed, s.velocity);
  }
  s.violation = largest_violation<D>(constraints, s.velocity);
  return s;
}

template OrcaSolution<2> solve_orca<2>(const std::vector<HalfSpace<2>>&, int, double,
                                       const Vec<2>&);
template OrcaSolution<3> solve_orca<3>(const std::vector<HalfSpace<3>>&, int, double,
                                       const Vec<3>&);
template double largest_violation<2>(const std::vector<HalfSpace<2>>&, const Vec<2>&, int);
template double largest_violation<3>(const std::vector<HalfSpace<3>>&, const Vec<3>&, int);

}  // namespace camx
