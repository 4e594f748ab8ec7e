// URDF loading (urdfdom, assimp), forward kinematics and arm collision (FCL) for the UR5.
#include "envs/robot.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "core/base/rng.h"
#include "envs/arm_collision.h"
#include "envs/ur5.h"
#include "test_util.h"

namespace camx {

namespace {

constexpr double kPi = std::numbers::pi;

std::shared_ptr<const Robot> builtin() {
  auto r = load_robot(ur5::builtin_urdf(), {}, ur5::kDof);
  EXPECT_TRUE(r.ok()) << r.error().message;
  return std::make_shared<const Robot>(std::move(*r));
}

// the published joint rotation (URDF files carry pi/2 to 11 digits)
constexpr double kHalfPi = 1.57079632679;

// the UR5 chain of SPEC section 5 written out as plain matrix products (base_link turned by pi
// in the arm's root frame, as in the reference description)
Eigen::Isometry3d reference_ee(const Eigen::Isometry3d& base, const double* q) {
  auto T = [](double x, double y, double z) {
    return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
  };
  auto R = [](double a, const Eigen::Vector3d& axis) {
    return Eigen::Isometry3d(Eigen::AngleAxisd(a, axis));
  };
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  return base * R(kPi, Z) * T(0, 0, 0.089159) * R(q[0], Z) * T(0, 0.13585, 0) * R(kHalfPi, Y) *
         R(q[1], Y) * T(0, -0.1197, 0.425) * R(q[2], Y) * T(0, 0, 0.39225) * R(kHalfPi, Y) *
         R(q[3], Y) * T(0, 0.093, 0) * R(q[4], Z) * T(0, 0, 0.09465) * T(0, 0.0823, 0) *
         R(-kPi / 2, X);
}

int link_index(const Robot& r, const std::string& name) {
  for (size_t l = 0; l < r.links.size(); ++l)
    if (r.links[l].name == name) return static_cast<int>(l);
  return -1;
}

// "l3", built by appending (GCC 12 warns falsely about nm("l", k))
std::string nm(const char* prefix, int k) {
  std::string s = prefix;
  s += std::to_string(k);
  return s;
}

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

std::string urdf_with(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" + body + "</robot>\n";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child) {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child +
         "\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" "
         "effort=\"1\" velocity=\"1\"/></joint>\n";
}

}  // namespace

TEST(Robot, BuiltinUr5HasFiveRevoluteJointsAndBoxesOnly) {
  auto r = builtin();
  EXPECT_EQ(r->dof(), 5);
  const char* names[5] = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                          "wrist_1_joint", "wrist_2_joint"};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(r->joints[r->controlled[k]].name, names[k]);
  EXPECT_FALSE(r->has_meshes);
  EXPECT_EQ(r->links.size(), 9u);  // world, base .. wrist_3, ee
  for (const RobotLink& l : r->links)
    for (const RobotShape& s : l.collision) EXPECT_EQ(s.kind, RobotShape::kBox) << l.name;
}

TEST(Robot, ForwardKinematicsMatchesThePlainChain) {
  auto r = builtin();
  const int ee = link_index(*r, "ee_link");
  ASSERT_GE(ee, 0);
  Stream rng(4, 0, 0, 0, StreamPurpose::kScene);
  std::vector<Eigen::Isometry3d> poses(r->links.size());
  for (int t = 0; t < 50; ++t) {
    double q[5];
    for (double& v : q) v = rng.uniform(-3.0f, 3.0f);
    const Eigen::Isometry3d base = ur5::bases()[t % 4];
    r->link_poses(base, q, poses.data());
    const Eigen::Isometry3d ref = reference_ee(base, q);
    EXPECT_LT((poses[ee].translation() - ref.translation()).norm(), 1e-12);
    EXPECT_LT((poses[ee].linear() - ref.linear()).norm(), 1e-12);
  }
  // at q = 0 the upper arm and forearm lie along -x, the offsets add up sideways (y) and the
  // wrist_3 offset points down
  const double zero[5] = {0, 0, 0, 0, 0};
  r->link_poses(Eigen::Isometry3d::Identity(), zero, poses.data());
  EXPECT_NEAR(poses[ee].translation().x(), -(0.425 + 0.39225), 1e-9);
  EXPECT_NEAR(poses[ee].translation().y(), -(0.13585 - 0.1197 + 0.093 + 0.0823), 1e-9);
  EXPECT_NEAR(poses[ee].translation().z(), 0.089159 - 0.09465, 1e-9);
}

TEST(Robot, ReferenceMeshDescriptionLoadsWithTheSameKinematics) {
  CAMX_REQUIRE_REFERENCE(urdf, "ur5/ur5.urdf");
  std::vector<std::string> warnings;
  auto mesh = load_robot(urdf, {}, 5, &warnings);
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  EXPECT_TRUE(mesh->has_meshes);
  // the base link's visual sits in a malformed tag: drawn with the collision mesh, said once
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("base_link"), std::string::npos) << warnings[0];
  const int base = link_index(*mesh, "base_link");
  ASSERT_GE(base, 0);
  ASSERT_EQ(mesh->links[base].visual.size(), 1u);
  EXPECT_EQ(mesh->links[base].visual[0].kind, RobotShape::kMesh);
  const int upper = link_index(*mesh, "upper_arm_link");
  ASSERT_FALSE(mesh->links[upper].collision.empty());
  EXPECT_GT(mesh->links[upper].collision[0].mesh->triangle_count(), 500);
  auto b = builtin();
  std::vector<Eigen::Isometry3d> pm(mesh->links.size()), pb(b->links.size());
  const double q[5] = {0.3, -1.2, 2.0, -0.4, 1.1};
  mesh->link_poses(ur5::bases()[2], q, pm.data());
  b->link_poses(ur5::bases()[2], q, pb.data());
  for (size_t l = 0; l < b->links.size(); ++l) {
    const int m = link_index(*mesh, b->links[l].name);
    ASSERT_GE(m, 0) << b->links[l].name;
    EXPECT_LT((pm[m].matrix() - pb[l].matrix()).norm(), 1e-12) << b->links[l].name;
  }
}

TEST(Robot, BadDescriptionsAreErrorsNamingTheFileAndElement) {
  const std::string dir = test::temp_dir("robot_bad");
  auto err = [](const Result<Robot>& r) {
    return r.ok() ? std::string("(loaded)") : r.error().message;
  };
  const std::string junk = write(dir + "/junk.urdf", "<robot name=\"x\"><link name=\"a\"></robot");
  EXPECT_NE(err(load_robot(junk, {}, 5)).find(junk + ": not a valid URDF"), std::string::npos);
  EXPECT_NE(err(load_robot(dir + "/none.urdf", {}, 5)).find("none.urdf: no such"),
            std::string::npos);
  // joints that do not form a tree, and nesting that would overflow the parser's stack, are
  // refused before the parser sees them (it loops forever on a self-parented joint)
  const std::string limit = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
  auto j = [&](const char* name, const char* parent, const char* child) {
    return std::string("<joint name=\"") + name + "\" type=\"revolute\"><parent link=\"" + parent +
           "\"/><child link=\"" + child + "\"/><axis xyz=\"0 0 1\"/>" + limit + "</joint>";
  };
  const std::string links = "<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>";
  const std::pair<std::string, std::string> trees[] = {
      {j("j1", "a", "b") + j("j2", "b", "a"), "the joints form a loop"},
      {j("j1", "a", "b") + j("j2", "b", "b"), "joint 'j2': link 'b' is its own parent"},
      {j("j1", "a", "c") + j("j2", "b", "c"), "link 'c' is the child of joints 'j1' and 'j2'"}};
  for (const auto& [joints, words] : trees) {
    const std::string f =
        write(dir + "/tree.urdf", "<robot name=\"x\">" + links + joints + "</robot>");
    EXPECT_NE(err(load_robot(f, {}, 2)).find(words), std::string::npos)
        << err(load_robot(f, {}, 2));
  }
  std::string deep = "<robot name=\"x\">";
  for (int k = 0; k < 100000; ++k) deep += "<a>";
  for (int k = 0; k < 100000; ++k) deep += "</a>";
  const std::string df = write(dir + "/deep.urdf", deep + "</robot>");
  EXPECT_NE(err(load_robot(df, {}, 2)).find("nested 100001 deep"), std::string::npos)
      << err(load_robot(df, {}, 2));
  std::string chain = "<link name=\"l0\"/>";
  for (int k = 1; k <= 5; ++k) {
    chain += joint(nm("j", k), k == 3 ? "prismatic" : "revolute", nm("l", k - 1), nm("l", k));
    chain += "<link name=\"" + nm("l", k) + "\"/>";
  }
  const std::string prismatic = write(dir + "/prismatic.urdf", urdf_with(chain));
  EXPECT_NE(err(load_robot(prismatic, {}, 5)).find("joint 'j3' is not revolute"), std::string::npos)
      << err(load_robot(prismatic, {}, 5));
  std::string three = "<link name=\"l0\"/>";
  for (int k = 1; k <= 3; ++k)
    three += joint(nm("j", k), "revolute", nm("l", k - 1), nm("l", k)) + "<link name=\"" +
             nm("l", k) + "\"/>";
  const std::string short_arm = write(dir + "/three.urdf", urdf_with(three));
  EXPECT_NE(err(load_robot(short_arm, {}, 5)).find("has 3 movable joint(s), the arm needs 5"),
            std::string::npos)
      << err(load_robot(short_arm, {}, 5));
  const std::string missing =
      write(dir + "/missing.urdf",
            urdf_with("<link name=\"a\"><collision><geometry><mesh filename=\"meshes/nope.stl\"/>"
                      "</geometry></collision></link>"));
  const std::string m = err(load_robot(missing, {}, 0));
  EXPECT_NE(m.find("link 'a' collision"), std::string::npos) << m;
  EXPECT_NE(m.find("nope.stl: cannot read the mesh: No such file or directory"), std::string::npos)
      << m;
  // a mesh path longer than the file system allows is an error, not an exception
  const std::string long_mesh =
      write(dir + "/long.urdf",
            urdf_with("<link name=\"a\"><visual><geometry><mesh filename=\"" +
                      std::string(5000, 'm') + ".stl\"/></geometry></visual></link>"));
  const std::string lm = err(load_robot(long_mesh, {}, 0));
  EXPECT_NE(lm.find("cannot read the mesh: File name too long"), std::string::npos) << lm;
  const std::string pkg =
      write(dir + "/pkg.urdf",
            urdf_with("<link name=\"a\"><visual><geometry><mesh filename=\"package://p/x.obj\"/>"
                      "</geometry></visual></link>"));
  const std::string p = err(load_robot(pkg, {dir + "/nowhere"}, 0));
  EXPECT_NE(p.find("package://p/x.obj' is not under any package search path"), std::string::npos)
      << p;
}

TEST(Robot, PackageUrisResolveThroughTheSearchPathAndMeshesAreRead) {
  const std::string dir = test::temp_dir("robot_pkg");
  std::filesystem::create_directories(dir + "/share/p/meshes");
  // a unit cube as OBJ: 8 vertices, 12 triangles
  write(dir + "/share/p/meshes/cube.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
        "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
        "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  const std::string urdf = write(
      dir + "/r.urdf",
      urdf_with(
          "<link name=\"a\"><collision><geometry><mesh filename=\"package://p/meshes/cube.obj\" "
          "scale=\"2 2 2\"/></geometry></collision></link>"));
  std::vector<std::string> warnings;
  auto r = load_robot(urdf, {dir + "/elsewhere", dir + "/share"}, 0, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const RobotShape& s = r->links[0].collision.at(0);
  EXPECT_EQ(s.kind, RobotShape::kMesh);
  EXPECT_EQ(s.mesh->vertex_count(), 8);
  EXPECT_EQ(s.mesh->triangle_count(), 12);
  float hi = 0;
  for (float v : s.mesh->vertices) hi = std::max(hi, v);
  EXPECT_FLOAT_EQ(hi, 2.0f);       // the scale is applied
  EXPECT_EQ(warnings.size(), 1u);  // no visual: drawn with the collision mesh
}

TEST(ArmCollision, ArmsTouchEachOtherAndTheCubesButNeverThemselves) {
  auto r = builtin();
  // two bases 0.5 apart facing each other: stretched out (q = 0, along -x / +x) they overlap
  Eigen::Isometry3d b0 = Eigen::Isometry3d::Identity(), b1 = Eigen::Isometry3d::Identity();
  b1.translation() = Eigen::Vector3d(-0.5, 0, 0);
  b1.rotate(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
  ArmCollision c(r, {b0, b1}, {});
  const int arms[2] = {0, 1};
  uint8_t hit[2];
  const double stretched[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  c.check(arms, 2, stretched, hit);
  EXPECT_TRUE(hit[0] && hit[1]);
  // turned away from each other (pan pi): no contact
  const double away[10] = {kPi, 0, 0, 0, 0, kPi, 0, 0, 0, 0};
  c.check(arms, 2, away, hit);
  EXPECT_FALSE(hit[0] || hit[1]);
  // one arm alone is never in collision, however folded (no self-collision)
  Stream rng(2, 0, 0, 0, StreamPurpose::kScene);
  for (int t = 0; t < 100; ++t) {
    double q[5];
    for (double& v : q) v = rng.uniform(-3.0f, 3.0f);
    c.check(arms, 1, q, hit);
    EXPECT_FALSE(hit[0]);
  }
  // a cube where the stretched arm's elbow is
  std::vector<Eigen::Isometry3d> poses(r->links.size());
  r->link_poses(b0, stretched, poses.data());
  const Eigen::Vector3d elbow = poses[link_index(*r, "forearm_link")].translation();
  ArmCollision cube(r, {b0}, {ArmBox{elbow, {0.02, 0.02, 0.02}}});
  cube.check(arms, 1, stretched, hit);
  EXPECT_TRUE(hit[0]);
  cube.check(arms, 1, away, hit);
  EXPECT_FALSE(hit[0]);
}

TEST(ArmCollision, PrimitivesEncloseTheMeshesOnTenThousandConfigurations) {
  CAMX_REQUIRE_REFERENCE(urdf, "ur5/ur5.urdf");
  auto mesh = load_robot(urdf, {}, 5);
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  ArmCollision m(std::make_shared<const Robot>(std::move(*mesh)), ur5::bases(), ur5::cubes());
  ArmCollision p(builtin(), ur5::bases(), ur5::cubes());
  Stream rng(11, 0, 0, 0, StreamPurpose::kScene);
  const int arms[4] = {0, 1, 2, 3};
  int mesh_hits = 0, prim_hits = 0, missed = 0;
  for (int t = 0; t < 10000; ++t) {
    double q[20];
    for (double& v : q) v = rng.uniform(-3.14159f, 3.14159f);
    uint8_t hm[4], hp[4];
    m.check(arms, 4, q, hm);
    p.check(arms, 4, q, hp);
    for (int a = 0; a < 4; ++a) {
      mesh_hits += hm[a];
      prim_hits += hp[a];
      missed += hm[a] && !hp[a];
    }
  }
  EXPECT_EQ(missed, 0);
  EXPECT_GT(mesh_hits, 1000);  // the test sees many contacts
  EXPECT_GE(prim_hits, mesh_hits);
  std::printf("10000 configurations x 4 arms: mesh contacts %d, primitive contacts %d, missed %d\n",
              mesh_hits, prim_hits, missed);
}

namespace {

// the fixed starts (or goals) of the four arms, arm-major
std::vector<double> fixed_angles(bool goals) {
  std::vector<double> q;
  for (int a = 0; a < ur5::kArms; ++a)
    for (int j = 0; j < ur5::kDof; ++j)
      q.push_back(goals ? ur5::goals()[a][j] : ur5::starts()[a][j]);
  return q;
}

}  // namespace

TEST(ArmCollision, ClearanceIsZeroExactlyInContact) {
  ArmCollision p(builtin(), ur5::bases(), ur5::cubes());
  ArmCollision pairs(builtin(), ur5::bases(), {});  // arm-arm contacts only
  Stream rng(12, 0, 0, 0, StreamPurpose::kScene);
  const int arms[4] = {0, 1, 2, 3};
  int touching = 0, apart = 0;
  for (int t = 0; t < 200; ++t) {
    double q[20], gap[20];
    for (double& v : q) v = rng.uniform(-3.14159f, 3.14159f);
    p.clearance(arms, 4, q, gap);
    uint8_t hit[4];
    p.check(arms, 4, q, hit);
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(gap[k * 5 + k], 0.0);
      bool any = false;
      for (int m = 0; m < 4; ++m) {
        if (m == k) continue;
        EXPECT_EQ(gap[k * 5 + m], gap[m * 5 + k]);
        const int two[2] = {k, m};
        double qq[10];
        std::copy(q + 5 * k, q + 5 * k + 5, qq);
        std::copy(q + 5 * m, q + 5 * m + 5, qq + 5);
        uint8_t h2[2];
        pairs.check(two, 2, qq, h2);
        EXPECT_EQ(h2[0] != 0, gap[k * 5 + m] == 0.0)
            << "arms " << k << ", " << m << " at try " << t;
        touching += h2[0];
        apart += !h2[0];
        any = any || h2[0];
      }
      any = any || gap[k * 5 + 4] == 0.0;
      EXPECT_EQ(hit[k] != 0, any) << "arm " << k << " at try " << t;
    }
  }
  EXPECT_GT(touching, 40);  // each pair counted from both arms
  EXPECT_GT(apart, 40);
  // the fixed starts and goals are contact-free
  for (bool goals : {false, true}) {
    std::vector<double> q = fixed_angles(goals);
    double gap[20];
    p.clearance(arms, 4, q.data(), gap);
    for (int k = 0; k < 4; ++k)
      for (int m = 0; m < 5; ++m) {
        if (m == k) continue;
        EXPECT_GT(gap[k * 5 + m], 0.0);
      }
  }
}

// The clearances at the fixed starts and goals with both descriptions (printed: the README's
// table). The primitives enclose the meshes, so they never clear more.
TEST(ArmCollision, PrimitivesNeverClearMoreThanTheMeshes) {
  CAMX_REQUIRE_REFERENCE(urdf, "ur5/ur5.urdf");
  auto mesh = load_robot(urdf, {}, 5);
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  ArmCollision m(std::make_shared<const Robot>(std::move(*mesh)), ur5::bases(), ur5::cubes());
  ArmCollision p(builtin(), ur5::bases(), ur5::cubes());
  const int arms[4] = {0, 1, 2, 3};
  auto compare = [&](const double* q, bool print) {
    double gm[20], gp[20];
    m.clearance(arms, 4, q, gm);
    p.clearance(arms, 4, q, gp);
    for (int k = 0; k < 4; ++k)
      for (int j = k + 1; j < 5; ++j) {
        EXPECT_LE(gp[k * 5 + j], gm[k * 5 + j] + 1e-9) << "arm " << k << " to " << j;
        if (print)
          std::printf("  arm %d to %s: primitives %.4f, meshes %.4f\n", k,
                      j < 4 ? ("arm " + std::to_string(j)).c_str() : "the cubes", gp[k * 5 + j],
                      gm[k * 5 + j]);
      }
  };
  for (bool goals : {false, true}) {
    std::printf("clearance (m) at the fixed %s:\n", goals ? "goals" : "starts");
    compare(fixed_angles(goals).data(), true);
  }
  Stream rng(13, 0, 0, 0, StreamPurpose::kScene);
  for (int t = 0; t < 12; ++t) {
    double q[20];
    for (double& v : q) v = rng.uniform(-3.14159f, 3.14159f);
    compare(q, false);
  }
}

}  // namespace camx
