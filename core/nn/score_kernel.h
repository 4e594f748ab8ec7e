// The CAM head's scoring kernel over flat buffers (ggml style): for one subgraph row with head
// projection z = W_h h + b1 (H) and a block of candidates with projections U = W_a a_j
// (H x B, candidate-minor), phi_j = w2 . relu(z + U[:, j]) + b2.
//
// W_h h is computed once per row and W_a a_j once per candidate; the relu-dot is fused and
// vectorised over candidates, so every candidate's sum runs over h in order, exactly as the
// plain reference does.
#pragma once

namespace camx {

// Candidates per block: U blocks are (H x kScoreBlock), padded with zeros past the count.
inline constexpr int kScoreBlock = 32;

// z: (H), u: (H x kScoreBlock), w2: (H) => phi: (n <= kScoreBlock)
void score_block(const float* z, const float* u, const float* w2, float b2, int hidden, int n,
                 float* phi);

// plain reference of score_block, scalar loops
void score_block_reference(const float* z, const float* u, const float* w2, float b2, int hidden,
                           int n, float* phi);

// U (H x kScoreBlock) = W_a (H x A) a_j for a block of candidates given transposed,
// actions_t (A x kScoreBlock), candidate-minor; columns past n are zero.
void project_actions(const float* wa, int hidden, int action_dim, const float* actions_t, int n,
                     float* u);

}  // namespace camx
