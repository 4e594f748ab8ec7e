// orca: Optimal Reciprocal Collision Avoidance (van den Berg, Guy, Lin and Manocha, 2011) as a
// method. Each agent's neighbours are its graph's (agents and obstacles within the sensing
// radius); each gives an ORCA half-space of velocities (an agent: half the avoidance of their
// truncated velocity obstacle, time horizon horizon_agents; an obstacle, a disc in the plane or
// a vertical cylinder: all of it, horizon_obstacles), and the linear program of orca_lp.h gives
// the velocity closest to the preferred one (the displacement of the agent's lowest-cost
// candidate, the env's preference). The env's dynamics then choose: the agent takes the
// candidate whose one-step displacement is closest to that velocity (ties to the lower cost).
// Velocities are displacements per step; times are steps.
#pragma once

#include <vector>

#include "core/policy/method.h"
#include "core/policy/orca_lp.h"

namespace camx {

struct OrcaParams {
  double radius = 0;             // an agent's and a neighbour's combined radius
  double horizon_agents = 0;     // steps ahead an agent avoids other agents
  double horizon_obstacles = 0;  // and obstacles
};

// an env's: the radius is its danger distance (a collision is a distance below it); both
// horizons are the steps two agents closing at the env's cruise speed take to cross its
// sensing radius, radius / (2 cruise_speed)
OrcaParams orca_params(const EnvSpec& spec);

template <int D>
struct OrcaNeighbour {
  Eigen::Matrix<double, D, 1> position, velocity;  // an obstacle's velocity is zero
  bool obstacle = false;
  bool vertical = false;  // a vertical cylinder (3-D): its half-space ignores heights
};

// The ORCA half-space a neighbour gives: p its position relative to the agent, v_self and
// v_other the velocities, horizon in steps, share the agent's part of the avoidance (1/2 with
// an agent, 1 with an obstacle). Inside the radius (in contact) the velocity obstacle of one
// step is used, as the paper does.
template <int D>
HalfSpace<D> orca_half_space(const Eigen::Matrix<double, D, 1>& p,
                             const Eigen::Matrix<double, D, 1>& v_self,
                             const Eigen::Matrix<double, D, 1>& v_other, double radius,
                             double horizon, double share);

// an agent's new velocity among its neighbours (obstacles' half-spaces first: the program keeps
// them exact when it cannot meet every one)
template <int D>
OrcaSolution<D> orca_velocity(const Eigen::Matrix<double, D, 1>& position,
                              const Eigen::Matrix<double, D, 1>& velocity,
                              const Eigen::Matrix<double, D, 1>& preferred, double max_speed,
                              const std::vector<OrcaNeighbour<D>>& neighbours,
                              const OrcaParams& params);

const Method& orca_method();

}  // namespace camx
