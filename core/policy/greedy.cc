#include "core/policy/greedy.h"

#include <cassert>

namespace camx {

void LowestCostMethod::act(const ActInput& in, int first, int n, PolicyScratch& s, float* actions,
                           ActionChoice* choices) const {
  const int nc = in.config.candidates;
  assert(nc >= 1 && n >= 1);
  draw_candidates(in.env, in.ep, in.config.preferred_candidate, in.case_seed, in.step, nc, first, n,
                  s);
  costs(in, first, n, s);
  emit_lowest_costs(in.env.spec().action_dim, nc, n, s, actions, choices);
}

namespace {

class GreedyMethod final : public LowestCostMethod {
 public:
  const char* name() const override { return "greedy"; }
  const char* help() const override {
    return "the candidate of the lowest preference cost, no CAM (needs no model)";
  }

 private:
  void costs(const ActInput& in, int first, int n, PolicyScratch& s) const override {
    for (int b = 0; b < n; ++b)
      make_min_exact(lazy_costs(in.env, in.ep, in.config.candidates, first, b, s), s);
  }
};

}  // namespace

const Method& greedy_method() {
  static const GreedyMethod m;
  return m;
}

}  // namespace camx
