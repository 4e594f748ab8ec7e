#include "core/policy/macbf.h"

namespace camx {

namespace {

class MacbfMethod final : public LearnedMethod {
 public:
  const char* name() const override { return "macbf"; }
  const char* help() const override {
    return "MACBF-GNN, a learned baseline trained as a control barrier function: its actor's "
           "action (a model file of its own)";
  }
  const char* second_network() const override { return "barrier"; }
  bool actor_squashes() const override { return false; }
  bool second_reads_action() const override { return false; }
  bool second_pools() const override { return false; }
};

}  // namespace

const LearnedMethod& macbf_method() {
  static const MacbfMethod m;
  return m;
}

}  // namespace camx
