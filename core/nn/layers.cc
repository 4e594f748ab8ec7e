#include "core/nn/layers.h"

#include <cmath>

namespace camx {

void init_linear(Linear& l, int in, int out, Stream& rng) {
  const float bound = 1.0f / std::sqrt(static_cast<float>(in));
  l.w.resize(out, in);
  for (Eigen::Index i = 0; i < l.w.size(); ++i) l.w.data()[i] = rng.uniform(-bound, bound);
  l.b.resize(out);
  for (Eigen::Index i = 0; i < l.b.size(); ++i) l.b[i] = rng.uniform(-bound, bound);
}

void init_mlp(Mlp2& m, int in, int hid, int out, Stream& rng) {
  init_linear(m.l0, in, hid, rng);
  init_linear(m.l2, hid, out, rng);
}

}  // namespace camx
