#include "envs/ur5.h"

#include <numbers>

namespace camx::ur5 {

const std::vector<Eigen::Isometry3d>& bases() {
  static const std::vector<Eigen::Isometry3d> b = [] {
    const double pi = std::numbers::pi;
    const double xy[kArms][2] = {{0, 0}, {0, 0.7}, {-0.7, 0.7}, {-0.7, 0}};
    const double yaw[kArms] = {0, pi / 2, pi, -pi / 2};
    std::vector<Eigen::Isometry3d> out;
    for (int a = 0; a < kArms; ++a) {
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.translation() = Eigen::Vector3d(xy[a][0], xy[a][1], 0);
      t.rotate(Eigen::AngleAxisd(yaw[a], Eigen::Vector3d::UnitZ()));
      out.push_back(t);
    }
    return out;
  }();
  return b;
}

const std::vector<ArmBox>& cubes() {
  static const std::vector<ArmBox> c = {
      {{0.3, 0.2, 0.5}, {0.1, 0.1, 0.1}},
      {{-0.3, 0.7, 0.4}, {0.1, 0.1, 0.05}},
      {{-0.65, 0.2, 0.6}, {0.05, 0.05, 0.05}},
      {{-0.3, -0.15, 0.2}, {0.05, 0.05, 0.3}},
  };
  return c;
}

const double (&starts())[kArms][kDof] {
  static const double s[kArms][kDof] = {{-1.1779, -0.3414, 0.5745, 0.4970, 0.0223},
                                        {-1.2718, -1.8337, -2.3275, -2.3395, -1.1448},
                                        {-0.8823, -1.5144, 1.8158, -0.9697, 0.5592},
                                        {-2.5443, -2.2023, -0.3280, -1.3407, 0.2624}};
  return s;
}

const double (&goals())[kArms][kDof] {
  static const double g[kArms][kDof] = {{-1.6204, -1.8012, 1.3837, -0.2504, -0.1386},
                                        {-0.8037, -0.8150, -0.2977, -2.1632, -1.3846},
                                        {-1.2907, -0.8662, -0.6167, 0.1944, -0.0410},
                                        {-0.4104, -2.2530, 2.2230, -0.3543, 0.0245}};
  return g;
}

std::string builtin_urdf() { return std::string(CAMX_SOURCE_DIR) + "/scenarios/robots/ur5.urdf"; }

}  // namespace camx::ur5
