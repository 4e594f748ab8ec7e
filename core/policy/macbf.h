// MACBF-GNN (the paper's learned baseline trained as a control barrier function): the actor's
// output is clipped; the barrier h(x) reads the state only.
#pragma once

#include "core/policy/learned.h"

namespace camx {

const LearnedMethod& macbf_method();

}  // namespace camx
