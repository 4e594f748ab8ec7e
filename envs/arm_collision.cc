#include "envs/arm_collision.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>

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
  std::vector<std::vector<Part>> arms;  // (bases) the parts of each arm
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> boxes;
  std::vector<Eigen::Isometry3d> poses;  // link poses of one arm
  // the broad phase's hierarchy: per listed arm and link, the union of its parts' boxes
  std::vector<int> link_first;                // (links + 1) parts of each link
  std::vector<fcl::AABBd> arm_box, link_box;  // (n), (n x links)
};

ArmCollision::ArmCollision(std::shared_ptr<const Robot> robot, std::vector<Eigen::Isometry3d> bases,
                           std::vector<ArmBox> boxes)
    : robot_(std::move(robot)),
      bases_(std::move(bases)),
      boxes_(std::move(boxes)),
      impl_(std::make_unique<Impl>()) {
  std::vector<std::pair<int, std::pair<Eigen::Isometry3d, Geometry>>> shapes;
  for (size_t l = 0; l < robot_->links.size(); ++l)
    for (const RobotShape& s : robot_->links[l].collision)
      shapes.push_back({static_cast<int>(l), {s.origin, geometry_of(s)}});
  // parts grouped by link (shapes are listed link by link)
  impl_->link_first.assign(robot_->links.size() + 1, 0);
  for (const auto& sh : shapes) ++impl_->link_first[sh.first + 1];
  for (size_t l = 0; l < robot_->links.size(); ++l)
    impl_->link_first[l + 1] += impl_->link_first[l];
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

void ArmCollision::pose(const int* arms, int n, const double* q) {
  const int dof = robot_->dof(), L = static_cast<int>(robot_->links.size());
  Impl& im = *impl_;
  im.arm_box.resize(n);
  im.link_box.resize(static_cast<size_t>(n) * L);
  for (int k = 0; k < n; ++k) {
    robot_->link_poses(bases_[arms[k]], q + static_cast<size_t>(k) * dof, im.poses.data());
    const auto& parts = im.arms[arms[k]];
    bool first_part = true;
    for (int l = 0; l < L; ++l) {
      fcl::AABBd& lb = im.link_box[static_cast<size_t>(k) * L + l];
      lb = fcl::AABBd();
      for (int p = im.link_first[l]; p < im.link_first[l + 1]; ++p) {
        parts[p].object->setTransform(im.poses[l] * parts[p].origin);
        parts[p].object->computeAABB();
        lb = p == im.link_first[l] ? parts[p].object->getAABB() : lb + parts[p].object->getAABB();
        im.arm_box[k] =
            first_part ? parts[p].object->getAABB() : im.arm_box[k] + parts[p].object->getAABB();
        first_part = false;
      }
    }
  }
}

void ArmCollision::clearance(const int* arms, int n, const double* q, double* gap) {
  pose(arms, n, q);
  const Impl& im = *impl_;
  auto distance = [](const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(&a, &b, request, result);
    return std::max(0.0, result.min_distance);  // FCL reports a negative distance in contact
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const auto& pk = im.arms[arms[k]];
    double* row = gap + static_cast<size_t>(k) * (n + 1);
    row[k] = 0;
    for (int m = k + 1; m < n; ++m) {
      double d = inf;
      for (const auto& a : pk)
        for (const auto& b : im.arms[arms[m]]) d = std::min(d, distance(*a.object, *b.object));
      row[m] = gap[static_cast<size_t>(m) * (n + 1) + k] = d;
    }
    double d = inf;
    for (const auto& a : pk)
      for (const auto& box : im.boxes) d = std::min(d, distance(*a.object, *box));
    row[n] = d;
  }
}

void ArmCollision::check(const int* arms, int n, const double* q, uint8_t* collide) {
  const int L = static_cast<int>(robot_->links.size());
  Impl& im = *impl_;
  pose(arms, n, q);
  for (int k = 0; k < n; ++k) collide[k] = 0;
  narrow_ = 0;
  fcl::CollisionRequestd request;  // one contact is enough
  auto touch = [&](const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
    if (!a.getAABB().overlap(b.getAABB())) return false;
    ++narrow_;
    fcl::CollisionResultd result;
    return fcl::collide(&a, &b, request, result) > 0;
  };
  auto has_parts = [&](int l) { return im.link_first[l + 1] > im.link_first[l]; };
  for (int k = 0; k < n; ++k) {
    const auto& pk = im.arms[arms[k]];
    for (int m = k + 1; m < n; ++m) {
      if ((collide[k] && collide[m]) || !im.arm_box[k].overlap(im.arm_box[m])) continue;
      const auto& pm = im.arms[arms[m]];
      bool hit = false;
      for (int a = 0; a < L && !hit; ++a) {
        if (!has_parts(a) || !im.link_box[static_cast<size_t>(k) * L + a].overlap(im.arm_box[m]))
          continue;
        for (int b = 0; b < L && !hit; ++b) {
          if (!has_parts(b) || !im.link_box[static_cast<size_t>(k) * L + a].overlap(
                                   im.link_box[static_cast<size_t>(m) * L + b]))
            continue;
          for (int pa = im.link_first[a]; pa < im.link_first[a + 1] && !hit; ++pa)
            for (int pb = im.link_first[b]; pb < im.link_first[b + 1] && !hit; ++pb)
              hit = touch(*pk[pa].object, *pm[pb].object);
        }
      }
      if (hit) collide[k] = collide[m] = 1;
    }
    if (collide[k]) continue;
    for (const auto& box : im.boxes) {
      if (!im.arm_box[k].overlap(box->getAABB())) continue;
      for (int a = 0; a < L && !collide[k]; ++a) {
        if (!has_parts(a) || !im.link_box[static_cast<size_t>(k) * L + a].overlap(box->getAABB()))
          continue;
        for (int pa = im.link_first[a]; pa < im.link_first[a + 1] && !collide[k]; ++pa)
          collide[k] = touch(*pk[pa].object, *box);
      }
      if (collide[k]) break;
    }
  }
}

}  // namespace camx
