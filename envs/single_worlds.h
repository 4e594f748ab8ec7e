// The single-agent worlds of SPEC section 5 (the interface is core/single_world.h): the point
// world (single integrator) and the single-agent dynamic Dubins, on the map [-2, 2]^2 among
// three fixed rectangles.
#pragma once

#include "core/base/single_world.h"

namespace camx {

// "point": p += 0.05 a, features [x, y]
const SingleWorld& point_world();
// "dubins-single": the dynamic Dubins car of envs/dubins.h alone, features [x, y, v, sin, cos]
const SingleWorld& dubins_single_world();

}  // namespace camx
