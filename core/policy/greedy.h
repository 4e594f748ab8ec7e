// The methods that take each agent's candidate of the lowest cost: greedy (the preference cost
// alone, no CAM, needs no model) and, over it, the potential field (the preference cost plus a
// repulsion).
#pragma once

#include "core/policy/method.h"

namespace camx {

class LowestCostMethod : public Method {
 public:
  // candidates => their costs (costs()) => the lowest of each agent's
  void act(const ActInput& in, int first, int n, PolicyScratch& s, float* actions,
           ActionChoice* choices) const final;

 protected:
  // the block's costs of draw_candidates (s.cost) made what the method minimises, exact where
  // the choice depends on them
  virtual void costs(const ActInput& in, int first, int n, PolicyScratch& s) const = 0;
};

const Method& greedy_method();

}  // namespace camx
