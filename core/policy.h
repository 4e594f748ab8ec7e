// Action selection (SPEC sections 1 and 4): candidates, preference, CAM scores composed by min
// over subgraphs, the admissible candidate with the lowest preference cost, else the argmax.
#pragma once

#include <string>
#include <vector>

#include "core/cam_model.h"
#include "core/cam_net.h"
#include "core/decompose.h"
#include "core/env.h"
#include "core/graph.h"
#include "core/result.h"
#include "core/score_kernel.h"

namespace camx {

enum class Method { kCam, kCamNoDecomp, kGreedy, kPotentialField, kDdpg, kMacbf };

struct BaselineModel;

const char* method_name(Method m);
Result<Method> parse_method(const std::string& name);
// every method, in the order messages list them
inline constexpr Method kMethods[] = {Method::kCam,    Method::kCamNoDecomp,
                                      Method::kGreedy, Method::kPotentialField,
                                      Method::kDdpg,   Method::kMacbf};
// the method scores candidates with a CAM (and so needs a CAM model)
inline bool uses_model(Method m) { return m == Method::kCam || m == Method::kCamNoDecomp; }
// whether a method works in an env (the potential field needs positions as state), else why not
Status method_applies(Method m, const EnvSpec& spec);
// the same with that many agents (a CAM needs EnvSpec::cam_min_agents)
Status method_applies(Method m, const EnvSpec& spec, int agents);
// whether a CAM was trained for an env (its name, edge and action dimensions), else
// "was trained for env 'drone' (edge_dim 20, action_dim 4), not for 'car' (...)"
Status model_fits_env(const CamModel& model, const EnvSpec& spec);
// the same for any network of (env, edge_dim, action_dim)
Status dims_fit_env(const std::string& env, int edge_dim, int action_dim, const EnvSpec& spec);

struct PolicyConfig {
  Method method = Method::kCam;
  int candidates = 2000;
  DecomposeLimits limits;
  // score candidates best-preference first and stop at the first admissible one; the choice is
  // identical to scoring every candidate on every subgraph
  bool early_exit = true;
  // the last candidate of each agent is the env's preferred action, where it has one
  // (make_candidates; the env's default: RunDefaults::preferred_candidate)
  bool preferred_candidate = false;
  // the potential field: whether agents repel as obstacles do (the baseline: yes; the learned
  // baselines' exploration and reference action: obstacles only), and the distance below which
  // the repulsion stops growing (the learned baselines: 0.1)
  bool field_agents = true;
  float field_min_distance = 1e-6f;
  // the learned baseline's networks (methods ddpg and macbf): the actor's action, clipped
  const BaselineModel* baseline = nullptr;
};

// Agents are encoded in fixed blocks of consecutive agents (agent i is in block i / kAgentBlock):
// all subgraphs of a block become the row blocks of one set of GEMMs. The block of an agent does
// not depend on the thread count, so neither do the results.
inline constexpr int kAgentBlock = 16;

// per-worker buffers, grown to the largest block and reused
struct PolicyScratch {
  std::vector<float> cand;       // (n_agents x n_cand x A) candidate actions
  std::vector<float> cost;       // (n_agents x n_cand) preference costs
  std::vector<float> cost_err;   // (n_agents x n_cand) bounds of estimated costs' errors
  std::vector<uint8_t> estimated;                           // (n_agents) some costs are estimates
  std::vector<int> window;                                  // candidates whose costs are made exact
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

struct ActionChoice {
  int candidate = -1;       // index into the agent's candidates
  bool admissible = false;  // some candidate was admissible (the "feasible" flag)
  int subgraphs = 0;
  float phi = 0.0f;  // composed phi of the chosen candidate (CAM methods)
};

// Candidates of (case seed, agent, step) drawn uniformly in [-1, 1]^A: (n x A).
void sample_candidates(uint64_t case_seed, int agent, int step, int n, int action_dim, float* out);

// Agent i's candidates at (case seed, step), as the policy and training draw them: uniform
// (sample_candidates), the last replaced by the env's preferred action when `preferred` and the
// env knows it (Env::preferred_action): (n x A).
void make_candidates(const Env& env, const Episode& ep, bool preferred, uint64_t case_seed,
                     int agent, int step, int n, float* out);

// Actions of the n consecutive agents first .. first + n - 1 => actions (n x A) and, when
// choices is not null, what was chosen (n). model may be null for kGreedy. Early exit and full
// evaluation choose the same candidates with the same composed phi.
void select_actions(const Env& env, const CamModel* model, const PolicyConfig& config,
                    const Episode& ep, const SwarmGraph& graph, int first, int n,
                    uint64_t case_seed, int step, PolicyScratch& scratch, float* actions,
                    ActionChoice* choices = nullptr);

// The composed phi a CAM method scores for one agent (the min over the subgraphs select_actions
// draws for (case seed, agent, step); kCamNoDecomp: one subgraph of every edge) of n given
// actions (n x A) => out (n)
void agent_phi(const Env& env, const CamModel& model, Method method, const DecomposeLimits& limits,
               const SwarmGraph& graph, int agent, uint64_t case_seed, int step,
               const float* actions, int n, PhiScratch& scratch, float* out);

// One agent's action (a block of one).
ActionChoice select_action(const Env& env, const CamModel* model, const PolicyConfig& config,
                           const Episode& ep, const SwarmGraph& graph, int agent,
                           uint64_t case_seed, int step, PolicyScratch& scratch, float* action);

}  // namespace camx
