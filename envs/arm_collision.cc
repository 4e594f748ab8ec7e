#include "envs/arm_collision.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

namespace camx {

namespace {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

Geometry geometry_of(const RobotShape& s) {
  switch (s.kind) {
    case RobotShape::kBox:
      return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case RobotShape::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.z());
    case RobotShape::kSphere:
      return std::make_shared<fcl::Sphered>(s.size.x());
    case RobotShape::kMesh: {
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      const MeshData& m = *s.mesh;
      std::vector<fcl::Vector3d> v(m.vertex_count());
      for (int i = 0; i < m.vertex_count(); ++i)
        v[i] = fcl::Vector3d(m.vertices[3 * i], m.vertices[3 * i + 1], m.vertices[3 * i + 2]);
      std::vector<fcl::Triangle> t(m.triangle_count());
      for (int i = 0; i < m.triangle_count(); ++i)
        t[i] = fcl::Triangle(m.triangles[3 * i], m.triangles[3 * i + 1], m.triangles[3 * i + 2]);
      bvh->beginModel();
      bvh->addSubModel(v, t);
      bvh->endModel();
      return bvh;
    }
  }
  return nullptr;
}

}  // namespace

struct ArmCollision::Impl {
  struct Part {
    int link = 0;
    Eigen::Isometry3d origin;
    std::unique_ptr<fcl::CollisionObjectd> object;
  };
  std::vector<std::vector<Part>> arms;                      // (bases) the parts of each arm
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> boxes;
  std::vector<Eigen::Isometry3d> poses;                     // link poses of one arm
};

ArmCollision::ArmCollision(std::shared_ptr<const Robot> robot, std::vector<Eigen::Isometry3d> bases,
                           std::vector<ArmBox> boxes)
    : robot_(std::move(robot)), bases_(std::move(bases)), boxes_(std::move(boxes)),
      impl_(std::make_unique<Impl>()) {
  std::vector<std::pair<int, std::pair<Eigen::Isometry3d, Geometry>>> shapes;
  for (size_t l = 0; l < robot_->links.size(); ++l)
    for (const RobotShape& s : robot_->links[l].collision)
      shapes.push_back({static_cast<int>(l), {s.origin, geometry_of(s)}});
  impl_->arms.resize(bases_.size());
  for (auto& arm : impl_->arms)
    for (const auto& [link, og] : shapes)
      arm.push_back({link, og.first, std::make_unique<fcl::CollisionObjectd>(og.second)});
  for (const ArmBox& b : boxes_) {
    auto o = std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Boxd>(2 * b.half.x(), 2 * b.half.y(), 2 * b.half.z()));
    fcl::Transform3d t = fcl::Transform3d::Identity();
    t.translation() = b.center;
    o->setTransform(t);
    o->computeAABB();
    impl_->boxes.push_back(std::move(o));
  }
  impl_->poses.resize(robot_->links.size());
}

ArmCollision::~ArmCollision() = default;
ArmCollision::ArmCollision(ArmCollision&&) noexcept = default;
ArmCollision& ArmCollision::operator=(ArmCollision&&) noexcept = default;

void ArmCollision::check(const int* arms, int n, const double* q, uint8_t* collide) {
  const int dof = robot_->dof();
  for (int k = 0; k < n; ++k) {
    robot_->link_poses(bases_[arms[k]], q + static_cast<size_t>(k) * dof, impl_->poses.data());
    for (Impl::Part& p : impl_->arms[arms[k]]) {
      p.object->setTransform(impl_->poses[p.link] * p.origin);
      p.object->computeAABB();
    }
    collide[k] = 0;
  }
  narrow_ = 0;
  fcl::CollisionRequestd request;  // one contact is enough
  auto touch = [&](const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
    if (!a.getAABB().overlap(b.getAABB())) return false;
    ++narrow_;
    fcl::CollisionResultd result;
    return fcl::collide(&a, &b, request, result) > 0;
  };
  for (int k = 0; k < n; ++k) {
    const auto& parts = impl_->arms[arms[k]];
    for (int m = k + 1; m < n; ++m) {
      if (collide[k] && collide[m]) continue;
      bool hit = false;
      for (const Impl::Part& a : parts) {
        for (const Impl::Part& b : impl_->arms[arms[m]])
          if (touch(*a.object, *b.object)) {
            hit = true;
            break;
          }
        if (hit) break;
      }
      if (hit) collide[k] = collide[m] = 1;
    }
    if (collide[k]) continue;
    for (const Impl::Part& a : parts) {
      for (const auto& box : impl_->boxes)
        if (touch(*a.object, *box)) {
          collide[k] = 1;
          break;
        }
      if (collide[k]) break;
    }
  }
}

}  // namespace camx
