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

namespace camx {

enum class Method { kCam, kCamNoDecomp, kGreedy };

const char* method_name(Method m);
Result<Method> parse_method(const std::string& name);

struct PolicyConfig {
  Method method = Method::kCam;
  int candidates = 2000;
  DecomposeLimits limits;
  // score candidates best-preference first and stop at the first admissible one; the choice is
  // identical to scoring every candidate on every subgraph
  bool early_exit = true;
};

// per-worker buffers, grown to the largest agent and reused
struct PolicyScratch {
  std::vector<float> cand;      // (n_cand x A) candidate actions
  std::vector<float> cost;      // (n_cand) preference costs
  std::vector<int> order;       // (n_cand) candidate indices, best preference first
  std::vector<float> h, z;      // (S x H) subgraph states, head projections
  std::vector<float> u;         // (H) projected action
  std::vector<int> sub_order;   // (S) subgraphs, the last one that refused a candidate first
  Subgraphs subgraphs;
  std::vector<int> decompose_scratch;
  EncoderScratch encoder;
};

struct ActionChoice {
  int candidate = -1;       // index into the candidates
  bool admissible = false;  // some candidate was admissible (the "feasible" flag)
  int subgraphs = 0;
  float phi = 0.0f;         // composed phi of the chosen candidate (CAM methods; see below)
};

// Candidates of (case seed, agent, step) drawn uniformly in [-1, 1]^A: (n x A).
void sample_candidates(uint64_t case_seed, int agent, int step, int n, int action_dim,
                       float* out);

// One agent's action. model may be null for kGreedy. With early exit, phi of an admissible
// choice is its composed score and, when none is admissible, the argmax's composed score.
ActionChoice select_action(const Env& env, const CamModel* model, const PolicyConfig& config,
                           const Episode& ep, const SwarmGraph& graph, int agent,
                           uint64_t case_seed, int step, PolicyScratch& scratch, float* action);

}  // namespace camx
