// The UR5 workspace of SPEC section 5: four arm bases, four static cubes, the fixed test starts
// and goals, and camx's built-in primitive description (scenarios/robots/ur5.urdf).
#pragma once

#include <string>
#include <vector>

#include "envs/arm_collision.h"

namespace camx::ur5 {

constexpr int kArms = 4;
constexpr int kDof = 5;  // shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2

// bases at (0,0,0), (0,0.7,0), (-0.7,0.7,0), (-0.7,0,0) with yaw 0, pi/2, pi, -pi/2
const std::vector<Eigen::Isometry3d>& bases();
const std::vector<ArmBox>& cubes();
// the fixed test starts and goals (radians), arm by arm
const double (&starts())[kArms][kDof];
const double (&goals())[kArms][kDof];

// the path of the built-in description in the source tree
std::string builtin_urdf();

}  // namespace camx::ur5
