// DDPG-GNN (the paper's learned baseline trained by reward): the actor squashes its action with
// tanh; the critic Q(x, a) reads the action and pools over the agents of its state.
#pragma once

#include "core/policy/learned.h"

namespace camx {

const LearnedMethod& ddpg_method();

}  // namespace camx
