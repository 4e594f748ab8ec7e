#include "core/train_loss.h"

#include <cmath>

#include "core/engine.h"

namespace camx {

template <class T>
LossTerms cam_loss(const CamParams<T>& p, const LossBatch& b, const LossConfig& cfg,
                   CamParams<T>& grad, int threads) {
  const T g1 = cfg.gamma_free, g2 = cfg.gamma_danger, g3 = cfg.gamma_pair, lam = cfg.lambda;
  // the four batches are independent: forward passes in parallel, then the loss, then the
  // backward passes in parallel, each into its own gradient, summed in a fixed order (the same
  // result for any thread count)
  const GraphBatch* batch[4] = {&b.free, &b.danger, &b.pair_now, &b.pair_next};
  std::vector<CamTape<T>> tape(4);
  parallel_indices(4, threads, [&](int k) {
    if (batch[k]->n_graphs > 0) tape[k] = cam_record(p, *batch[k]);
  });
  std::vector<VecT<T>> dphi(4);
  LossTerms terms;
  if (const int n = b.free.n_graphs; n > 0) {
    dphi[0].resize(n);
    for (int i = 0; i < n; ++i) {
      const T s = g1 - tape[0].phi[i];
      terms.free += s > T(0) ? static_cast<double>(s) / n : 0.0;
      dphi[0][i] = s > T(0) ? T(-1) / T(n) : T(0);
    }
  }
  if (const int n = b.danger.n_graphs; n > 0) {
    dphi[1].resize(n);
    for (int i = 0; i < n; ++i) {
      const T s = g2 + tape[1].phi[i];
      terms.danger += s > T(0) ? static_cast<double>(s) / n : 0.0;
      dphi[1][i] = s > T(0) ? T(1) / T(n) : T(0);
    }
  }
  if (const int n = b.pair_now.n_graphs; n > 0) {
    dphi[2].resize(n);
    dphi[3].resize(n);
    for (int i = 0; i < n; ++i) {
      const T now = tape[2].phi[i], next = tape[3].phi[i];
      const T s = g3 - (next - now + lam * now);
      terms.pair += s > T(0) ? static_cast<double>(s) / n : 0.0;
      dphi[2][i] = s > T(0) ? (T(1) - lam) / T(n) : T(0);
      dphi[3][i] = s > T(0) ? T(-1) / T(n) : T(0);
    }
  }
  std::vector<CamParams<T>> part(4, p.zeros_like());
  parallel_indices(4, threads, [&](int k) {
    if (batch[k]->n_graphs > 0) cam_backward(p, tape[k], dphi[k], part[k]);
  });
  for (const CamParams<T>& g : part) {
    std::vector<T*> dst;
    grad.for_each([&](auto& x) { dst.push_back(x.data()); });
    size_t k = 0;
    g.for_each([&](const auto& x) {
      for (Eigen::Index i = 0; i < x.size(); ++i) dst[k][i] += x.data()[i];
      ++k;
    });
  }
  return terms;
}

template LossTerms cam_loss<float>(const CamParams<float>&, const LossBatch&, const LossConfig&, CamParams<float>&, int);
template LossTerms cam_loss<double>(const CamParams<double>&, const LossBatch&, const LossConfig&, CamParams<double>&, int);

double clip_grad_norm(CamParams<float>& grad, double max_norm) {
  double ss = 0;
  grad.for_each([&](const auto& a) { ss += a.template cast<double>().squaredNorm(); });
  const double norm = std::sqrt(ss);
  const double coef = max_norm / (norm + 1e-6);
  if (coef < 1.0) grad.for_each([&](auto& a) { a *= static_cast<float>(coef); });
  return norm;
}

Adam::Adam(const CamParams<float>& like, double lr, double wd, double b1, double b2, double eps)
    : m_(like.zeros_like()), v_(like.zeros_like()), lr_(lr), wd_(wd), b1_(b1), b2_(b2), eps_(eps) {}

void Adam::step(CamParams<float>& params, const CamParams<float>& grad) {
  ++t_;
  std::vector<float*> ps, ms, vs;
  std::vector<const float*> gs;
  std::vector<Eigen::Index> sizes;
  params.for_each([&](auto& a) {
    ps.push_back(a.data());
    sizes.push_back(a.size());
  });
  grad.for_each([&](const auto& a) { gs.push_back(a.data()); });
  m_.for_each([&](auto& a) { ms.push_back(a.data()); });
  v_.for_each([&](auto& a) { vs.push_back(a.data()); });
  const double bc1 = 1.0 - std::pow(b1_, static_cast<double>(t_));
  const double bc2 = 1.0 - std::pow(b2_, static_cast<double>(t_));
  const float step = static_cast<float>(lr_ / bc1);
  const float sqrt_bc2 = static_cast<float>(std::sqrt(bc2));
  const float b1 = static_cast<float>(b1_), b2 = static_cast<float>(b2_);
  const float wd = static_cast<float>(wd_), eps = static_cast<float>(eps_);
  for (size_t k = 0; k < ps.size(); ++k) {
    for (Eigen::Index i = 0; i < sizes[k]; ++i) {
      const float g = gs[k][i] + wd * ps[k][i];
      ms[k][i] = b1 * ms[k][i] + (1.0f - b1) * g;
      vs[k][i] = b2 * vs[k][i] + (1.0f - b2) * g * g;
      ps[k][i] -= step * ms[k][i] / (std::sqrt(vs[k][i]) / sqrt_bc2 + eps);
    }
  }
}

double ReduceOnPlateau::step(double metric, double lr) {
  if (!has_best_ || metric < best_ * (1.0 - threshold_)) {
    best_ = metric;
    has_best_ = true;
    bad_ = 0;
    return lr;
  }
  if (++bad_ > patience_) {
    bad_ = 0;
    return std::max(lr * factor_, min_lr_);
  }
  return lr;
}

}  // namespace camx
