// greedy: every agent takes its candidate of the lowest preference cost, no CAM (needs no model).
#pragma once

#include "core/policy/method.h"

namespace camx {

const Method& greedy_method();

}  // namespace camx
