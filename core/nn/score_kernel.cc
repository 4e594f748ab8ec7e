#include "core/nn/score_kernel.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

namespace camx {

void score_block_reference(const float* z, const float* u, const float* w2, float b2, int hidden,
                           int n, float* phi) {
  for (int j = 0; j < n; ++j) {
    float acc = 0.0f;
    for (int h = 0; h < hidden; ++h) {
      acc = std::fma(w2[h], std::max(z[h] + u[h * kScoreBlock + j], 0.0f), acc);
    }
    phi[j] = acc + b2;
  }
}

void score_block(const float* z, const float* u, const float* w2, float b2, int hidden, int n,
                 float* phi) {
  assert(n >= 0 && n <= kScoreBlock);
#if defined(__AVX2__) && defined(__FMA__)
  static_assert(kScoreBlock == 32, "four 8-float accumulators per block");
  __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
  const __m256 zero = _mm256_setzero_ps();
  for (int h = 0; h < hidden; ++h) {
    const __m256 zh = _mm256_set1_ps(z[h]);
    const __m256 wh = _mm256_set1_ps(w2[h]);
    const float* row = u + static_cast<size_t>(h) * kScoreBlock;
    a0 = _mm256_fmadd_ps(wh, _mm256_max_ps(_mm256_add_ps(zh, _mm256_loadu_ps(row)), zero), a0);
    a1 = _mm256_fmadd_ps(wh, _mm256_max_ps(_mm256_add_ps(zh, _mm256_loadu_ps(row + 8)), zero), a1);
    a2 = _mm256_fmadd_ps(wh, _mm256_max_ps(_mm256_add_ps(zh, _mm256_loadu_ps(row + 16)), zero), a2);
    a3 = _mm256_fmadd_ps(wh, _mm256_max_ps(_mm256_add_ps(zh, _mm256_loadu_ps(row + 24)), zero), a3);
  }
  alignas(32) float out[kScoreBlock];
  const __m256 b = _mm256_set1_ps(b2);
  _mm256_store_ps(out, _mm256_add_ps(a0, b));
  _mm256_store_ps(out + 8, _mm256_add_ps(a1, b));
  _mm256_store_ps(out + 16, _mm256_add_ps(a2, b));
  _mm256_store_ps(out + 24, _mm256_add_ps(a3, b));
  std::copy(out, out + n, phi);
#else
  score_block_reference(z, u, w2, b2, hidden, n, phi);
#endif
}

void project_actions(const float* wa, int hidden, int action_dim, const float* actions_t, int n,
                     float* u) {
  assert(n >= 0 && n <= kScoreBlock);
  for (int h = 0; h < hidden; ++h) {
    float* row = u + static_cast<size_t>(h) * kScoreBlock;
    const float* w = wa + static_cast<size_t>(h) * action_dim;
    // one contiguous pass per action dimension (vectorised over the block's candidates)
    for (int j = 0; j < kScoreBlock; ++j) row[j] = 0.0f;
    for (int c = 0; c < action_dim; ++c) {
      const float wc = w[c];
      const float* ac = actions_t + static_cast<size_t>(c) * kScoreBlock;
      for (int j = 0; j < kScoreBlock; ++j) row[j] = std::fma(wc, ac[j], row[j]);
    }
    for (int j = n; j < kScoreBlock; ++j) row[j] = 0.0f;
  }
}

}  // namespace camx
