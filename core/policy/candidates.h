// Candidate actions and their preference costs (SPEC sections 1 and 4), shared by the methods
// that choose among candidates (cam, greedy, potential-field), and the per-worker scratch.
#pragma once

#include <cstdint>
#include <vector>

#include "core/base/env.h"
#include "core/nn/cam_forward.h"
#include "core/nn/score_kernel.h"
#include "core/policy/decompose.h"

namespace camx {

// Agents are encoded in fixed blocks of consecutive agents (agent i is in block i / kAgentBlock):
// all subgraphs of a block become the row blocks of one set of GEMMs. The block of an agent does
// not depend on the thread count, so neither do the results.
inline constexpr int kAgentBlock = 16;

struct ActionChoice {
  int candidate = -1;       // index into the agent's candidates
  bool admissible = false;  // some candidate was admissible (the "feasible" flag)
  int subgraphs = 0;
  float phi = 0.0f;  // composed phi of the chosen candidate (CAM methods)
};

// per-worker buffers, grown to the largest block and reused
struct PolicyScratch {
  std::vector<float> cand;         // (n_agents x n_cand x A) candidate actions
  std::vector<float> cost;         // (n_agents x n_cand) preference costs
  std::vector<float> cost_err;     // (n_agents x n_cand) bounds of estimated costs' errors
  std::vector<uint8_t> estimated;  // (n_agents) some costs are estimates
  std::vector<int> window;         // candidates whose costs are made exact
  std::vector<float> window_cand, window_cost, window_pos;  // their actions, costs, positions
  std::vector<float> next_pos;   // (n_cand x pos_dim) next positions (potential field)
  std::vector<int> order;        // (n_cand) candidate indices of the block being scored
  std::vector<uint64_t> keys;    // (n_cand) (cost, index) order keys
  std::vector<float> bound;      // (n_cand) upper bounds of composed phi from partial scoring
  std::vector<uint64_t> sorted;  // (n_cand) keys past the first block, bucketed by cost
  std::vector<int> bucket_start, cursor;  // (n_buckets + 1), (n_buckets)
  std::vector<float> h, z;                // (S x H) subgraph states, head projections, all agents
  std::vector<int> agent_sub;             // (n_agents + 1) each agent's range of subgraphs
  std::vector<int> sub_order;             // (S of one agent) the last subgraph that refused first
  std::vector<float> ablock;              // (A x kScoreBlock) actions of one block of candidates
  std::vector<float> u;                   // (H x kScoreBlock) their projections
  std::vector<float> phi, phi_min;        // (kScoreBlock) one subgraph's and the composed scores
  Subgraphs subgraphs, one;               // the block's subgraphs; one agent's before shifting
  std::vector<int> decompose_scratch;
  EncoderScratch encoder;
};

// Candidates of (case seed, agent, step) drawn uniformly in [-1, 1]^A: (n x A).
void sample_candidates(uint64_t case_seed, int agent, int step, int n, int action_dim, float* out);

// Agent i's candidates at (case seed, step), as the policy and training draw them: uniform
// (sample_candidates), the last replaced by the env's preferred action when `preferred` and the
// env knows it (Env::preferred_action): (n x A).
void make_candidates(const Env& env, const Episode& ep, bool preferred, uint64_t case_seed,
                     int agent, int step, int n, float* out);

// The candidates of agents first .. first + n - 1 and their costs => s.cand, s.cost, with the
// env's estimates where it has them (s.estimated, s.cost_err).
void draw_candidates(const Env& env, const Episode& ep, bool preferred, uint64_t case_seed,
                     int step, int nc, int first, int n, PolicyScratch& s);

// One agent's preference costs: the env's estimates (each within +-err of the exact cost)
// where it has them, made exact where a choice depends on them. A cost left estimated is
// provably not one the choice depends on, so every choice is the one the exact costs give.
struct LazyCosts {
  const Env& env;
  const Episode& ep;
  int agent, A, nc;
  const float* cand;   // (nc x A)
  float* cost;         // (nc)
  const float* err;    // (nc)
  uint8_t& estimated;  // 0: every cost exact
};
// block agent b's costs of draw_candidates (agent first + b)
LazyCosts lazy_costs(const Env& env, const Episode& ep, int nc, int first, int b, PolicyScratch& s);

// the exact costs of the candidates s.window => s.window_cost
void make_window_exact(const LazyCosts& l, PolicyScratch& s);
// every cost exact
void make_all_exact(const LazyCosts& l);
// the lowest cost exact: a candidate whose lower bound is above the lowest upper bound cannot
// have it
void make_min_exact(const LazyCosts& l, PolicyScratch& s);
// the kScoreBlock lowest (cost, index) keys exact
void make_first_block_exact(const LazyCosts& l, PolicyScratch& s);

// block agent b takes candidate c.candidate => actions (row b), choices[b]
void emit_choice(int action_dim, int nc, int b, const ActionChoice& c, const PolicyScratch& s,
                 float* actions, ActionChoice* choices);
// every agent of the block takes its lowest-cost candidate
void emit_lowest_costs(int action_dim, int nc, int n, const PolicyScratch& s, float* actions,
                       ActionChoice* choices);

}  // namespace camx
