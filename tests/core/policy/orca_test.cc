#include "core/policy/orca.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/policy/method.h"
#include "envs/registry.h"

namespace camx {
namespace {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

// Holonomic agents (velocity is the action) driven by orca_velocity: each prefers its goal at
// full speed (less when nearer); every agent's new velocity is computed from the same state,
// then all move. Returns the least distance between two agents over the run.
template <int D>
struct Holonomic {
  std::vector<Vec<D>> pos, vel, goal;
  double speed = 0.1;
  OrcaParams params{1.0, 20.0, 20.0};  // combined radius 1 (two discs of 0.5), 20 steps
  double turn = 0;  // 2-D: the preferred velocity turned left by this (radians) until near

  double run(int steps, int& arrived) {
    double least = std::numeric_limits<double>::infinity();
    arrived = -1;
    const size_t n = pos.size();
    for (int t = 0; t < steps; ++t) {
      std::vector<Vec<D>> next(n);
      for (size_t i = 0; i < n; ++i) {
        std::vector<OrcaNeighbour<D>> nb;
        for (size_t j = 0; j < n; ++j)
          if (j != i) nb.push_back({pos[j], vel[j], false, false});
        const Vec<D> to_goal = goal[i] - pos[i];
        Vec<D> pref = to_goal.norm() > speed ? Vec<D>(to_goal.normalized() * speed) : to_goal;
        if constexpr (D == 2)
          if (to_goal.norm() > speed) pref = Eigen::Rotation2Dd(turn) * pref;
        next[i] = orca_velocity<D>(pos[i], vel[i], pref, speed, nb, params).velocity;
      }
      bool all = true;
      for (size_t i = 0; i < n; ++i) {
        vel[i] = next[i];
        pos[i] += vel[i];
        all = all && (pos[i] - goal[i]).norm() < 1e-3;
      }
      for (size_t i = 0; i < n; ++i)
        for (size_t j = i + 1; j < n; ++j) least = std::min(least, (pos[i] - pos[j]).norm());
      if (all) {
        arrived = t + 1;
        break;
      }
    }
    return least;
  }
};

// (Exactly symmetric encounters deadlock ORCA: on the velocity obstacle's axis the nearest way
// out is to slow down, for both agents alike, as in RVO2, whose examples perturb the preferred
// velocities. The two agents' lanes below are a tenth of the radius apart; the four agents at
// the corners of a square prefer a heading 0.1 rad left of their goals' (a roundabout), else
// they jam at the centre, creeping round it at a fiftieth of their speed. camx's agents prefer
// their best random candidate, which is never exactly on the axis.)
TEST(Orca, TwoHolonomicAgentsSwapPlacesHeadOnWithoutContact) {
  Holonomic<2> w;
  w.pos = {Vec<2>(-4, 0.05), Vec<2>(4, -0.05)};
  w.goal = {Vec<2>(4, 0.05), Vec<2>(-4, -0.05)};
  w.vel = {Vec<2>::Zero(), Vec<2>::Zero()};
  int arrived;
  const double least = w.run(400, arrived);
  EXPECT_GE(least, 1.0 - 1e-6);  // never closer than the combined radius
  EXPECT_GT(arrived, 80);        // 8 units at 0.1 per step, with a detour
  EXPECT_LT(arrived, 200);
}

TEST(Orca, FourHolonomicAgentsSwapCornersWithoutContact) {
  Holonomic<2> w;
  for (int k = 0; k < 4; ++k) {
    const double a = std::numbers::pi / 2 * k + std::numbers::pi / 4;
    w.pos.push_back(Vec<2>(4 * std::cos(a), 4 * std::sin(a)));
    w.goal.push_back(-w.pos.back());
    w.vel.push_back(Vec<2>::Zero());
  }
  w.turn = 0.1;
  int arrived;
  const double least = w.run(600, arrived);
  EXPECT_GE(least, 1.0 - 1e-6);
  EXPECT_GT(arrived, 80);  // 8 units at 0.1 per step, with a detour
  EXPECT_LT(arrived, 200);
}

TEST(Orca, FourHolonomicAgentsSwapInSpaceWithoutContact) {
  Holonomic<3> w;
  const Vec<3> corners[4] = {Vec<3>(3, 0, 0.5), Vec<3>(-3, 0, -0.5), Vec<3>(0, 3, -0.5),
                             Vec<3>(0, -3, 0.5)};
  for (const Vec<3>& c : corners) {
    w.pos.push_back(c);
    w.goal.push_back(-c + Vec<3>(0.05 * w.pos.size(), -0.03 * w.pos.size(), 0));
    w.vel.push_back(Vec<3>::Zero());
  }
  int arrived;
  const double least = w.run(600, arrived);
  EXPECT_GE(least, 1.0 - 1e-6);
  EXPECT_GT(arrived, 60);
  EXPECT_LT(arrived, 400);
}

// each agent takes half the avoidance: the two half-planes' offsets from the agents' velocities
// are opposite, and with their current velocities preferred the two changes are opposite and
// put the relative velocity on the velocity obstacle's boundary
TEST(Orca, EachAgentTakesHalfTheAvoidance) {
  const Vec<2> pa(0, 0), pb(3, 0.4), va(0.1, 0.0), vb(-0.08, 0.01);
  const double R = 1.0, tau = 20;
  const HalfPlane ha = orca_half_space<2>(pb - pa, va, vb, R, tau, 0.5);
  const HalfPlane hb = orca_half_space<2>(pa - pb, vb, va, R, tau, 0.5);
  EXPECT_NEAR((ha.point - va + (hb.point - vb)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((ha.normal + hb.normal).norm(), 0.0, 1e-12);
  EXPECT_GT((ha.point - va).norm(), 1e-3);  // they were on a collision course
  const OrcaParams p{R, tau, tau};
  const Vec<2> a = orca_velocity<2>(pa, va, va, 1.0, {{pb, vb, false, false}}, p).velocity;
  const Vec<2> b = orca_velocity<2>(pb, vb, vb, 1.0, {{pa, va, false, false}}, p).velocity;
  EXPECT_NEAR((a - va + (b - vb)).norm(), 0.0, 1e-12);
  // the new relative velocity grazes the truncated cone: the closest approach within tau
  // steps is the combined radius
  const Vec<2> rel = a - b, d = pb - pa;
  const double t = std::clamp(d.dot(rel) / rel.squaredNorm(), 0.0, tau);
  EXPECT_NEAR((d - t * rel).norm(), R, 1e-9);
}

// an obstacle takes the whole avoidance (it does not move)
TEST(Orca, AnObstacleTakesNoShare) {
  const Vec<2> v(0.1, 0.0), p(3, 0.4);
  const HalfPlane agent = orca_half_space<2>(p, v, Vec<2>::Zero(), 1.0, 20, 0.5);
  const HalfPlane obstacle = orca_half_space<2>(p, v, Vec<2>::Zero(), 1.0, 20, 1.0);
  EXPECT_NEAR((obstacle.point - v - 2 * (agent.point - v)).norm(), 0.0, 1e-12);
}

// agents in contact are pushed apart within one step
TEST(Orca, AgentsInContactMoveApart) {
  const Vec<2> p(0.6, 0);  // closer than the combined radius 1
  const OrcaParams params{1.0, 20, 20};
  const Vec<2> a = orca_velocity<2>(Vec<2>::Zero(), Vec<2>::Zero(), Vec<2>(0.1, 0), 0.2,
                                    {{p, Vec<2>::Zero(), false, false}}, params)
                       .velocity;
  EXPECT_LT(a.x(), 0.0);
}

// surrounded on every side: no velocity meets all constraints, and the fallback still gives
// one within the speed limit that violates them least
TEST(Orca, ASurroundedAgentFallsBackToTheLeastViolation) {
  std::vector<OrcaNeighbour<2>> nb;
  for (int k = 0; k < 6; ++k) {
    const double a = k * std::numbers::pi / 3;
    const Vec<2> at(1.1 * std::cos(a), 1.1 * std::sin(a));
    nb.push_back({at, -0.1 * at.normalized(), false, false});  // all closing in
  }
  const OrcaSolution<2> s =
      orca_velocity<2>(Vec<2>::Zero(), Vec<2>::Zero(), Vec<2>(0.1, 0), 0.1, nb, {1.0, 20, 20});
  EXPECT_FALSE(s.feasible);
  EXPECT_GT(s.violation, 0.0);
  EXPECT_LE(s.velocity.norm(), 0.1 + 1e-12);
  EXPECT_LT(s.velocity.norm(), 0.02);  // symmetric pressure: it stays about where it is
}

// vertical cylinders (the drone's obstacles) constrain the horizontal velocity only
TEST(Orca, ACylinderIgnoresHeights) {
  const OrcaParams params{1.0, 20, 20};
  const Vec<3> at(2, 0.3, 5);  // the cylinder's axis, far above the agent
  std::vector<OrcaNeighbour<3>> nb = {{at, Vec<3>::Zero(), true, true}};
  const Vec<3> pref(0.1, 0, 0.05);
  const OrcaSolution<3> s =
      orca_velocity<3>(Vec<3>(0, 0, 0), Vec<3>(0.1, 0, 0.05), pref, 0.2, nb, params);
  EXPECT_TRUE(s.feasible);
  EXPECT_NEAR(s.velocity.z(), 0.05, 1e-12);  // its climb is its own
  // in the plane it no longer meets the cylinder within the horizon
  const Eigen::Vector2d v = s.velocity.head<2>(), d = at.head<2>();
  const double t = std::clamp(d.dot(v) / v.squaredNorm(), 0.0, 20.0);
  EXPECT_GE((d - t * v).norm(), 1.0 - 1e-9);
  EXPECT_GT((s.velocity - pref).norm(), 1e-3);  // it had to turn
}

TEST(Orca, RunsOnTheEnvsWithVelocitiesAndRefusesTheOthers) {
  for (const char* name : {"car", "dubins", "drone"}) {
    const Env* env = find_env(name);
    ASSERT_NE(env, nullptr);
    EXPECT_TRUE(orca_method().applies(env->spec()).ok()) << name;
    EXPECT_GT(env->spec().cruise_speed, 0.0f) << name;
  }
  const Env* ur5 = find_env("ur5");
  ASSERT_NE(ur5, nullptr);
  EXPECT_FALSE(orca_method().applies(ur5->spec()).ok());
  // the env's radius and horizons
  const OrcaParams p = orca_params(find_env("car")->spec());
  EXPECT_FLOAT_EQ(static_cast<float>(p.radius), find_env("car")->spec().danger_dist);
  EXPECT_NEAR(p.horizon_agents, 15.0, 1e-4);  // 1.5 / (2 x 0.05)
}

}  // namespace
}  // namespace camx
