// Robot arms from URDF (urdfdom): the link tree, the joints with their origins, axes and limits,
// collision and visual geometry (URDF primitives, or meshes read with assimp from STL, DAE or
// OBJ files resolved relative to the URDF file or through `package://` search paths), and the
// forward kinematics of every link frame from the controlled joint angles.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace camx {

struct MeshData {
  std::vector<float> vertices;      // (n x 3), the URDF's scale applied
  std::vector<float> normals;       // (n x 3) per vertex
  std::vector<uint32_t> triangles;  // (t x 3)
  int vertex_count() const { return static_cast<int>(vertices.size() / 3); }
  int triangle_count() const { return static_cast<int>(triangles.size() / 3); }
};

struct RobotShape {
  enum Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full extents; cylinder: radius, -,
                                                   // length (along z); sphere: radius
  std::shared_ptr<const MeshData> mesh;            // kMesh
  std::string file;                                // kMesh: the resolved path
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
  float rgba[4] = {0.7f, 0.7f, 0.7f, 1.0f};                  // visual colour (the URDF material's)
};

struct RobotLink {
  std::string name;
  int parent = -1;  // parent link, -1 for the root (links are stored parents first)
  int joint = -1;   // the joint from the parent
  std::vector<RobotShape> collision, visual;
};

struct RobotJoint {
  std::string name;
  bool movable = false;  // revolute or continuous (fixed otherwise)
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // parent link => joint frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = -1e9, upper = 1e9;
  int child = -1;    // link
  int q_index = -1;  // which controlled angle drives it, -1 when fixed (or held at 0)
};

struct Robot {
  std::string path;
  std::vector<RobotLink> links;
  std::vector<RobotJoint> joints;
  std::vector<int> controlled;  // joint indices of the controlled angles, in chain order
  bool has_meshes = false;
  int dof() const { return static_cast<int>(controlled.size()); }
  // base pose and controlled angles (dof) => the world pose of every link frame (links.size())
  void link_poses(const Eigen::Isometry3d& base, const double* q, Eigen::Isometry3d* out) const;
};

// Reads a URDF: the first `dof` movable joints from the root are the controlled ones (further
// movable joints are held at 0). A file that does not parse, a mesh that cannot be found or
// read, a controlled joint that is not revolute or continuous, or fewer than `dof` movable
// joints are errors naming the file and the element. A link whose visual is missing while it has
// collision geometry draws its collision geometry (noted once in *warnings).
Result<Robot> load_robot(const std::string& urdf_path,
                         const std::vector<std::string>& package_paths, int dof,
                         std::vector<std::string>* warnings = nullptr);

}  // namespace camx
