// The training loss of SPEC section 7 and the optimiser pieces (Adam with weight decay,
// gradient-norm clipping, reduce-on-plateau learning rate), PyTorch's semantics throughout.
#pragma once

#include "core/cam_grad.h"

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
// `threads` workers (0: all cores) with the same result for any count.
template <class T>
LossTerms cam_loss(const CamParams<T>& p, const LossBatch& batch, const LossConfig& cfg,
                   CamParams<T>& grad, int threads = 1);

// scales grad so that its global L2 norm is at most max_norm; returns the norm before
double clip_grad_norm(CamParams<float>& grad, double max_norm);

class Adam {
 public:
  explicit Adam(const CamParams<float>& like, double lr = 1e-3, double weight_decay = 1e-8,
                double beta1 = 0.9, double beta2 = 0.999, double eps = 1e-8);
  // one step of torch.optim.Adam (weight decay added to the gradient)
  void step(CamParams<float>& params, const CamParams<float>& grad);
  double lr() const { return lr_; }
  void set_lr(double lr) { lr_ = lr; }
  int64_t steps() const { return t_; }
  void set_steps(int64_t t) { t_ = t; }
  CamParams<float>& first_moment() { return m_; }
  const CamParams<float>& first_moment() const { return m_; }
  const CamParams<float>& second_moment() const { return v_; }
  CamParams<float>& second_moment() { return v_; }

 private:
  CamParams<float> m_, v_;
  double lr_, wd_, b1_, b2_, eps_;
  int64_t t_ = 0;
};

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
