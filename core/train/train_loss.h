// The training loss of SPEC section 7 and the optimiser pieces (Adam with weight decay,
// gradient-norm clipping, reduce-on-plateau learning rate), PyTorch's semantics throughout.
#pragma once

#include "core/base/phase_clock.h"

#include <cmath>
#include <vector>

#include "core/nn/cam_backprop.h"

namespace camx {

struct LossConfig {
  float gamma_free = 0.01f;    // g1: free states want phi >= g1
  float gamma_danger = 0.01f;  // g2: danger states want phi <= -g2
  float gamma_pair = 0.01f;    // g3: consecutive free pairs want phi' - phi + lambda phi >= g3
  float lambda = 0.1f;
};

// the mini-batches of one update: free transitions, danger transitions, consecutive free pairs
struct LossBatch {
  GraphBatch free, danger;
  GraphBatch pair_now, pair_next;  // graph g of pair_next follows graph g of pair_now
};

struct LossTerms {
  double free = 0, danger = 0, pair = 0;
  double total() const { return free + danger + pair; }
};

// mean_free relu(g1 - phi) + mean_danger relu(g2 + phi)
//   + mean_pairs relu(g3 - (phi(x', a') - phi(x, a) + lambda phi(x, a)));
// an empty set adds nothing. Gradients are added into grad. The three terms run on up to
// `threads` workers (0: all cores) with the same result for any count; a clock, when given,
// adds the forward and backward passes' wall time.
template <class T>
LossTerms cam_loss(const CamParams<T>& p, const LossBatch& batch, const LossConfig& cfg,
                   CamParams<T>& grad, int threads = 1, PhaseClock* clock = nullptr);

// the three terms from phi of the four sets (free, danger, pair now, pair next; n_of[k] values
// each, n_of[3] == n_of[2]) and d loss / d phi of every value into dphi[0..3]
template <class T>
LossTerms loss_terms(const VecT<T>* const phi[4], const int n_of[4], const LossConfig& cfg,
                     VecT<T>* dphi);

// scales grad so that its global L2 norm is at most max_norm; returns the norm before.
// P is any parameter set with for_each over its float arrays (CamParams, MlpParams).
template <class P>
double clip_grad_norm(P& grad, double max_norm) {
  double ss = 0;
  grad.for_each([&](const auto& a) { ss += a.template cast<double>().squaredNorm(); });
  const double norm = std::sqrt(ss);
  const double coef = max_norm / (norm + 1e-6);
  if (coef < 1.0) grad.for_each([&](auto& a) { a *= static_cast<float>(coef); });
  return norm;
}

// torch.optim.Adam (weight decay added to the gradient) over a parameter set P; or, after
// decouple_weight_decay(), AdamW (optax.adamw, torch.optim.AdamW: the decay lr x wd x p applied to
// the parameters beside the Adam step, outside its moments)
template <class P>
class AdamOf {
 public:
  explicit AdamOf(const P& like, double lr = 1e-3, double weight_decay = 1e-8, double beta1 = 0.9,
                  double beta2 = 0.999, double eps = 1e-8)
      : m_(like.zeros_like()),
        v_(like.zeros_like()),
        lr_(lr),
        wd_(weight_decay),
        b1_(beta1),
        b2_(beta2),
        eps_(eps) {}
  void step(P& params, const P& grad) {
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
    const float decay = static_cast<float>(lr_ * wd_);
    for (size_t k = 0; k < ps.size(); ++k) {
      for (Eigen::Index i = 0; i < sizes[k]; ++i) {
        float g = gs[k][i];
        if (decoupled_)
          ps[k][i] -= decay * ps[k][i];  // first, as torch.optim.AdamW
        else
          g += wd * ps[k][i];
        ms[k][i] = b1 * ms[k][i] + (1.0f - b1) * g;
        vs[k][i] = b2 * vs[k][i] + (1.0f - b2) * g * g;
        ps[k][i] -= step * ms[k][i] / (std::sqrt(vs[k][i]) / sqrt_bc2 + eps);
      }
    }
  }
  void decouple_weight_decay() { decoupled_ = true; }
  bool decoupled() const { return decoupled_; }
  double lr() const { return lr_; }
  void set_lr(double lr) { lr_ = lr; }
  int64_t steps() const { return t_; }
  void set_steps(int64_t t) { t_ = t; }
  P& first_moment() { return m_; }
  const P& first_moment() const { return m_; }
  const P& second_moment() const { return v_; }
  P& second_moment() { return v_; }

 private:
  P m_, v_;
  double lr_, wd_, b1_, b2_, eps_;
  bool decoupled_ = false;
  int64_t t_ = 0;
};

using Adam = AdamOf<CamParams<float>>;

// torch.optim.lr_scheduler.ReduceLROnPlateau in mode "min" with a relative threshold
class ReduceOnPlateau {
 public:
  ReduceOnPlateau(double factor = 0.5, int patience = 10, double min_lr = 1e-5,
                  double threshold = 1e-4)
      : factor_(factor), min_lr_(min_lr), threshold_(threshold), patience_(patience) {}
  // a new value of the watched metric => the learning rate to use from now on
  double step(double metric, double lr);

  // the scheduler's memory, for checkpoints
  struct State {
    double best = 0;
    bool has_best = false;
    int bad = 0;
  };
  State state() const { return {best_, has_best_, bad_}; }
  void restore(const State& s) {
    best_ = s.best;
    has_best_ = s.has_best;
    bad_ = s.bad;
  }

 private:
  double factor_, min_lr_, threshold_;
  int patience_;
  double best_ = 0;
  bool has_best_ = false;
  int bad_ = 0;
};

}  // namespace camx
