#include "core/policy/ddpg.h"

namespace camx {

namespace {

class DdpgMethod final : public LearnedMethod {
 public:
  const char* name() const override { return "ddpg"; }
  const char* help() const override {
    return "DDPG-GNN, a learned baseline trained by reward: its actor's action (a model file of "
           "its own)";
  }
  const char* second_network() const override { return "critic"; }
  bool actor_squashes() const override { return true; }
  bool second_reads_action() const override { return true; }
  bool second_pools() const override { return true; }
};

}  // namespace

const LearnedMethod& ddpg_method() {
  static const DdpgMethod m;
  return m;
}

}  // namespace camx
