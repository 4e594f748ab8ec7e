// The CAM network's forward pass (SPEC section 2): subgraph encoding and the scoring head.
#pragma once

#include <vector>

#include "core/base/graph.h"
#include "core/nn/cam_model.h"

namespace camx {

// Per-worker buffers for the encoder; they grow to the largest agent seen and are then reused.
struct EncoderScratch {
  std::vector<float> n0, msg0, pre0;  // (n_edges x H) edge embeddings, layer-0 messages, n-part
  std::vector<float> rows, msg, pre;  // (R x H) per-row buffers, R = sum of subgraph sizes
  std::vector<float> tmp;             // (max(n_edges, R) x H) hidden layers of the MLPs
  std::vector<float> mproj;           // (S x H) m-part of the edge update per subgraph
  std::vector<float> agg;             // (2 x H) per-type aggregation
};

// edges of one agent => h of every subgraph.
// feature: (n_edges x E), type: (n_edges), h_out: (S x H).
// What does not depend on the subgraph (edge embeddings, layer-0 messages and the n-part of the
// first edge update) is computed once for all subgraphs.
void encode_subgraphs(const CamModel& model, const float* feature, const uint8_t* type, int n_edges,
                      const Subgraphs& subgraphs, EncoderScratch& scratch, float* h_out);

// edges of one agent and its subgraphs, n actions (n x A) => the composed phi of each action,
// the min over the subgraphs (out: n), through the same kernels the policy scores with;
// scratch.h and scratch.z hold (S x H)
struct PhiScratch {
  EncoderScratch encoder;
  std::vector<float> h, z, at, u, phi;
};
void subgraphs_phi(const CamModel& model, const float* feature, const uint8_t* type, int n_edges,
                   const Subgraphs& subgraphs, const float* actions, int n, PhiScratch& scratch,
                   float* out);

// floating-point operations of the products encode_subgraphs performs (2 per multiply-add)
double encoder_flops(const CamModel& model, int n_edges, const Subgraphs& subgraphs);

// h (S x H) => z = W_h h + b1 (S x H), the action-independent part of the head.
void project_head(const CamModel& model, const float* h, int n_sub, float* z);

// Plain reference forward pass of one graph (the listed edges), scalar loops, no precomputation.
std::vector<float> encode_reference(const CamModel& model, const float* feature,
                                    const uint8_t* type, const int* edges, int n);
float phi_reference(const CamModel& model, const std::vector<float>& h, const float* action);

}  // namespace camx
