// The CAM methods (SPEC sections 1, 3 and 4): every candidate scored by phi on the agent's
// subgraphs, the scores composed by min; the admissible candidate (phi > threshold) with the
// lowest preference cost, else the argmax of phi. `cam` decomposes the graph at random into
// small subgraphs; `cam-nodecomp` scores the whole graph as one.
#pragma once

#include "core/policy/method.h"

namespace camx {

const Method& cam_method();           // "cam"
const Method& cam_nodecomp_method();  // "cam-nodecomp"

// The composed phi a CAM method scores for one agent (the min over the subgraphs it draws for
// (case seed, agent, step); without decomposition one subgraph of every edge) of n given
// actions (n x A) => out (n)
void agent_phi(const Env& env, const CamModel& model, bool decompose, const DecomposeLimits& limits,
               const SwarmGraph& graph, int agent, uint64_t case_seed, int step,
               const float* actions, int n, PhiScratch& scratch, float* out);

}  // namespace camx
