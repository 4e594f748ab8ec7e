// potential-field: the reference's non-learned baseline. Each candidate costs 0.03 x its
// preference cost plus 0.1 (1/d - 1/D)^2 for every neighbour within D of the next position;
// the agent takes the lowest total (needs no model; positions as state).
#pragma once

#include "core/policy/greedy.h"

namespace camx {

const Method& potential_field_method();

}  // namespace camx
