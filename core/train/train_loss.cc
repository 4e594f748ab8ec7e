#include "core/train/train_loss.h"

#include <cmath>

#include "core/engine/engine.h"

namespace camx {

template <class T>
LossTerms loss_terms(const VecT<T>* const phi[4], const int n_of[4], const LossConfig& cfg,
                     VecT<T>* dphi) {
  const T g1 = cfg.gamma_free, g2 = cfg.gamma_danger, g3 = cfg.gamma_pair, lam = cfg.lambda;
  LossTerms terms;
  if (const int n = n_of[0]; n > 0) {
    dphi[0].resize(n);
    for (int i = 0; i < n; ++i) {
      const T s = g1 - (*phi[0])[i];
      terms.free += s > T(0) ? static_cast<double>(s) / n : 0.0;
      dphi[0][i] = s > T(0) ? T(-1) / T(n) : T(0);
    }
  }
  if (const int n = n_of[1]; n > 0) {
    dphi[1].resize(n);
    for (int i = 0; i < n; ++i) {
      const T s = g2 + (*phi[1])[i];
      terms.danger += s > T(0) ? static_cast<double>(s) / n : 0.0;
      dphi[1][i] = s > T(0) ? T(1) / T(n) : T(0);
    }
  }
  if (const int n = n_of[2]; n > 0) {
    dphi[2].resize(n);
    dphi[3].resize(n);
    for (int i = 0; i < n; ++i) {
      const T now = (*phi[2])[i], next = (*phi[3])[i];
      const T s = g3 - (next - now + lam * now);
      terms.pair += s > T(0) ? static_cast<double>(s) / n : 0.0;
      dphi[2][i] = s > T(0) ? (T(1) - lam) / T(n) : T(0);
      dphi[3][i] = s > T(0) ? T(-1) / T(n) : T(0);
    }
  }
  return terms;
}

template LossTerms loss_terms<float>(const VecT<float>* const[4], const int[4], const LossConfig&,
                                     VecT<float>*);
template LossTerms loss_terms<double>(const VecT<double>* const[4], const int[4], const LossConfig&,
                                      VecT<double>*);

template <class T>
LossTerms cam_loss(const CamParams<T>& p, const LossBatch& b, const LossConfig& cfg,
                   CamParams<T>& grad, int threads, PhaseClock* clock) {
  PhaseClock unused;
  PhaseClock& c = clock ? *clock : unused;
  // the four batches are independent: forward passes in parallel, then the loss, then the
  // backward passes in parallel, each into its own gradient, summed in a fixed order (the same
  // result for any thread count)
  const GraphBatch* batch[4] = {&b.free, &b.danger, &b.pair_now, &b.pair_next};
  std::vector<CamTape<T>> tape(4);
  // the body's products forward, and twice them backward
  for (const GraphBatch* g : batch)
    c.add_flops(3 * gnn_record_flops<T>(p, g->offset.empty() ? 0 : g->offset.back()));
  c.time("forward", [&] {
    parallel_indices(4, threads, [&](int k) {
      if (batch[k]->n_graphs > 0) tape[k] = cam_record(p, *batch[k]);
    });
  });
  std::vector<VecT<T>> dphi(4);
  const VecT<T>* phi[4] = {&tape[0].phi, &tape[1].phi, &tape[2].phi, &tape[3].phi};
  const int sizes[4] = {b.free.n_graphs, b.danger.n_graphs, b.pair_now.n_graphs,
                        b.pair_next.n_graphs};
  const LossTerms terms = loss_terms(phi, sizes, cfg, dphi.data());
  std::vector<CamParams<T>> part(4, p.zeros_like());
  c.time("backward", [&] {
    parallel_indices(4, threads, [&](int k) {
      if (batch[k]->n_graphs > 0) cam_backward(p, tape[k], dphi[k], part[k]);
    });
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

template LossTerms cam_loss<float>(const CamParams<float>&, const LossBatch&, const LossConfig&,
                                   CamParams<float>&, int, PhaseClock*);
template LossTerms cam_loss<double>(const CamParams<double>&, const LossBatch&, const LossConfig&,
                                    CamParams<double>&, int, PhaseClock*);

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
