#include "envs/robot.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <assimp/Importer.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>

#include "core/io/input_file.h"

namespace camx {

namespace {

namespace fs = std::filesystem;

// The nesting depth of an XML text, without recursion (the XML parsers recurse per element and
// overflow the stack on deeply nested input): elements opened and not closed, skipping
// comments, CDATA, declarations, processing instructions and quoted attribute values.
int xml_depth(const std::string& t) {
  int depth = 0, deepest = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] != '<') continue;
    auto skip_to = [&](const char* end) {
      const size_t at = t.find(end, i);
      i = at == std::string::npos ? t.size() : at + std::strlen(end) - 1;
    };
    if (t.compare(i, 4, "<!--") == 0) {
      skip_to("-->");
    } else if (t.compare(i, 9, "<![CDATA[") == 0) {
      skip_to("]]>");
    } else if (t.compare(i, 2, "<?") == 0) {
      skip_to("?>");
    } else if (t.compare(i, 2, "<!") == 0) {
      skip_to(">");
    } else if (t.compare(i, 2, "</") == 0) {
      --depth;
      skip_to(">");
    } else {
      // an opening tag: to its '>' outside quotes; "/>" closes it at once
      char quote = 0;
      size_t j = i + 1;
      for (; j < t.size(); ++j) {
        if (quote) {
          if (t[j] == quote) quote = 0;
        } else if (t[j] == '"' || t[j] == '\'') {
          quote = t[j];
        } else if (t[j] == '>') {
          break;
        }
      }
      const bool empty = j < t.size() && j > i + 1 && t[j - 1] == '/';
      if (!empty) deepest = std::max(deepest, ++depth);
      i = j;
    }
  }
  return deepest;
}

// The joints of a URDF must form a tree of its links (urdfdom itself loops forever on a joint
// whose parent is its child): every joint names a parent and a child link, no link is the child
// of two joints, and following parents from any link ends at a root.
Status check_joint_tree(const std::string& text, const std::string& path) {
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error())
    return Error{path + ": not a valid URDF robot description (XML error at line " +
                 std::to_string(doc.ErrorRow()) + ": " + doc.ErrorDesc() + ")"};
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return Error{path + ": not a valid URDF robot description (no <robot> element)"};
  std::map<std::string, std::string> parent_of, joint_of;  // child link => parent link, joint
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const std::string jn = name ? name : "(unnamed)";
    const TiXmlElement* pe = j->FirstChildElement("parent");
    const TiXmlElement* ce = j->FirstChildElement("child");
    const char* parent = pe ? pe->Attribute("link") : nullptr;
    const char* child = ce ? ce->Attribute("link") : nullptr;
    if (!parent || !child)
      return Error{path + ": joint '" + jn + "' needs <parent link=...> and <child link=...>"};
    if (std::string(parent) == child)
      return Error{path + ": joint '" + jn + "': link '" + child + "' is its own parent"};
    if (auto it = joint_of.find(child); it != joint_of.end())
      return Error{path + ": link '" + child + "' is the child of joints '" + it->second +
                   "' and '" + jn + "' (the joints must form a tree)"};
    parent_of[child] = parent;
    joint_of[child] = jn;
  }
  for (const auto& [link, up] : parent_of) {
    std::string at = link;
    for (size_t steps = 0; parent_of.count(at); ++steps) {
      if (steps > parent_of.size())
        return Error{path + ": the joints form a loop through link '" + link + "' (joint '" +
                     joint_of.at(link) + "'); they must form a tree"};
      at = parent_of.at(at);
    }
  }
  return Ok{};
}

// urdfdom reports through console_bridge: collect its messages for our error instead of
// letting them go to the terminal
class Collect : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN)
      messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

Eigen::Isometry3d pose_of(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

Result<std::string> resolve_mesh(const std::string& urdf_path, const std::string& uri,
                                 const std::vector<std::string>& package_paths) {
  const std::string pkg = "package://", file = "file://";
  if (uri.rfind(pkg, 0) == 0) {
    const std::string rest = uri.substr(pkg.size());
    std::string tried;
    for (const std::string& dir : package_paths) {
      const fs::path p = fs::path(dir) / rest;
      if (path_exists(p.string())) return p.string();
      tried += (tried.empty() ? "" : ", ") + p.string();
    }
    return Error{"'" + uri + "' is not under any package search path" +
                 (tried.empty() ? std::string(" (none given)") : " (tried " + tried + ")")};
  }
  const std::string path = uri.rfind(file, 0) == 0 ? uri.substr(file.size()) : uri;
  fs::path p(path);
  if (p.is_relative()) p = fs::path(urdf_path).parent_path() / p;
  if (auto st = check_input_file(p.string(), "mesh", kMaxMeshBytes); !st) return st.error();
  return p.string();
}

Result<std::shared_ptr<const MeshData>> read_mesh(const std::string& path,
                                                  const Eigen::Vector3d& scale) {
  if (auto st = check_input_file(path, "mesh", kMaxMeshBytes); !st) return st.error();
  Assimp::Importer imp;
  const aiScene* s =
      imp.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                             aiProcess_GenSmoothNormals | aiProcess_PreTransformVertices);
  if (!s || s->mNumMeshes == 0)
    return Error{"cannot read the mesh " + path + ": " +
                 (s ? std::string("it holds no mesh") : std::string(imp.GetErrorString()))};
  auto m = std::make_shared<MeshData>();
  for (unsigned k = 0; k < s->mNumMeshes; ++k) {
    const aiMesh* me = s->mMeshes[k];
    const uint32_t first = static_cast<uint32_t>(m->vertex_count());
    for (unsigned v = 0; v < me->mNumVertices; ++v) {
      const aiVector3D& p = me->mVertices[v];
      m->vertices.insert(m->vertices.end(),
                         {static_cast<float>(p.x * scale.x()), static_cast<float>(p.y * scale.y()),
                          static_cast<float>(p.z * scale.z())});
      const aiVector3D n = me->HasNormals() ? me->mNormals[v] : aiVector3D(0, 0, 1);
      m->normals.insert(m->normals.end(), {n.x, n.y, n.z});
    }
    for (unsigned f = 0; f < me->mNumFaces; ++f) {
      if (me->mFaces[f].mNumIndices != 3) continue;  // points and lines after triangulation
      for (int c = 0; c < 3; ++c) m->triangles.push_back(first + me->mFaces[f].mIndices[c]);
    }
  }
  if (m->triangles.empty()) return Error{"the mesh " + path + " has no triangles"};
  return std::shared_ptr<const MeshData>(std::move(m));
}

using MeshCache = std::map<std::string, std::shared_ptr<const MeshData>>;

Result<RobotShape> shape_of(const urdf::GeometrySharedPtr& g, const urdf::Pose& origin,
                            const std::string& urdf_path, const std::string& where,
                            const std::vector<std::string>& package_paths, MeshCache& cache) {
  RobotShape s;
  s.origin = pose_of(origin);
  if (!g) return Error{urdf_path + ": " + where + " has no geometry"};
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g);
      s.kind = RobotShape::kBox;
      s.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      s.kind = RobotShape::kCylinder;
      s.size = Eigen::Vector3d(c.radius, c.radius, c.length);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& c = static_cast<const urdf::Sphere&>(*g);
      s.kind = RobotShape::kSphere;
      s.size = Eigen::Vector3d::Constant(c.radius);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      auto path = resolve_mesh(urdf_path, m.filename, package_paths);
      if (!path) return Error{urdf_path + ": " + where + ": " + path.error().message};
      const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
      const std::string key = *path + "|" + std::to_string(scale.x()) + "," +
                              std::to_string(scale.y()) + "," + std::to_string(scale.z());
      auto it = cache.find(key);
      if (it == cache.end()) {
        auto mesh = read_mesh(*path, scale);
        if (!mesh) return Error{urdf_path + ": " + where + ": " + mesh.error().message};
        it = cache.emplace(key, *mesh).first;
      }
      s.kind = RobotShape::kMesh;
      s.mesh = it->second;
      s.file = *path;
      break;
    }
    default:
      return Error{urdf_path + ": " + where + " has an unknown geometry type"};
  }
  return s;
}

}  // namespace

void Robot::link_poses(const Eigen::Isometry3d& base, const double* q,
                       Eigen::Isometry3d* out) const {
  for (size_t l = 0; l < links.size(); ++l) {
    const RobotLink& link = links[l];
    if (link.parent < 0) {
      out[l] = base;
      continue;
    }
    const RobotJoint& j = joints[link.joint];
    Eigen::Isometry3d t = out[link.parent] * j.origin;
    if (j.q_index >= 0) t.rotate(Eigen::AngleAxisd(q[j.q_index], j.axis));
    out[l] = t;
  }
}

namespace {

// a link's collision and visual shapes (a link without a readable visual drawn with its
// collision geometry, said once in warnings)
Status link_shapes(const urdf::LinkConstSharedPtr& ul, const std::string& path,
                   const std::vector<std::string>& package_paths, MeshCache& cache, RobotLink& link,
                   bool& warned, std::vector<std::string>* warnings) {
  for (const auto& c : ul->collision_array) {
    auto s = shape_of(c->geometry, c->origin, path, "link '" + ul->name + "' collision",
                      package_paths, cache);
    if (!s) return s.error();
    link.collision.push_back(*s);
  }
  for (const auto& v : ul->visual_array) {
    auto s = shape_of(v->geometry, v->origin, path, "link '" + ul->name + "' visual", package_paths,
                      cache);
    if (!s) return s.error();
    if (v->material) {
      s->rgba[0] = v->material->color.r;
      s->rgba[1] = v->material->color.g;
      s->rgba[2] = v->material->color.b;
      s->rgba[3] = v->material->color.a;
    }
    link.visual.push_back(*s);
  }
  if (link.visual.empty() && !link.collision.empty()) {
    link.visual = link.collision;
    if (warnings && !warned)
      warnings->push_back(path + ": link '" + ul->name +
                          "' has no (readable) visual; it is drawn with its collision geometry");
    warned = true;
  }
  return Ok{};
}

// the description's text checked (size, nesting, one tree of joints) and parsed by urdfdom, its
// messages kept for the error
Result<urdf::ModelInterfaceSharedPtr> parse_description(const std::string& path) {
  if (!path_exists(path)) return Error{path + ": no such robot description"};
  if (auto st = check_input_file(path, "robot description", kMaxRobotBytes); !st) return st.error();
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) return Error{path + ": cannot read the robot description"};
  }
  constexpr int kMaxXmlDepth = 64;  // a URDF needs 4
  if (const int d = xml_depth(text); d > kMaxXmlDepth)
    return Error{path + ": elements nested " + std::to_string(d) + " deep, more than the " +
                 std::to_string(kMaxXmlDepth) + " a robot description may nest"};
  if (auto st = check_joint_tree(text, path); !st) return st.error();
  urdf::ModelInterfaceSharedPtr model;
  std::string messages;
  {
    // console_bridge's handler is process-wide
    static std::mutex mu;
    std::lock_guard<std::mutex> lock(mu);
    Collect collect;
    console_bridge::useOutputHandler(&collect);
    model = urdf::parseURDF(text);
    console_bridge::restorePreviousOutputHandler();
    messages = collect.messages;
  }
  if (!model || !model->getRoot())
    return Error{path + ": not a valid URDF robot description" +
                 (messages.empty() ? std::string() : " (" + messages + ")")};
  return model;
}

}  // namespace

Result<Robot> load_robot(const std::string& path, const std::vector<std::string>& package_paths,
                         int dof, std::vector<std::string>* warnings) {
  auto parsed = parse_description(path);
  if (!parsed) return parsed.error();
  const urdf::ModelInterfaceSharedPtr model = *parsed;
  Robot r;
  r.path = path;
  MeshCache cache;
  bool warned = false;
  // links parents first, walking the tree from the root in the order of the child joints
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> todo = {{model->getRoot(), -1}};
  for (size_t k = 0; k < todo.size(); ++k) {
    const auto [ul, joint] = todo[k];
    RobotLink link;
    link.name = ul->name;
    link.joint = joint;
    link.parent = joint >= 0 ? -2 : -1;  // filled below
    if (Status st = link_shapes(ul, path, package_paths, cache, link, warned, warnings); !st)
      return st.error();
    for (const RobotShape& s : link.collision)
      r.has_meshes = r.has_meshes || s.kind == RobotShape::kMesh;
    const int index = static_cast<int>(r.links.size());
    if (joint >= 0) {
      r.joints[joint].child = index;
      for (int p = 0; p < index; ++p)
        if (r.links[p].name == model->getJoint(r.joints[joint].name)->parent_link_name)
          link.parent = p;
    }
    r.links.push_back(std::move(link));
    for (const auto& uj : ul->child_joints) {
      RobotJoint j;
      j.name = uj->name;
      j.origin = pose_of(uj->parent_to_joint_origin_transform);
      j.axis = Eigen::Vector3d(uj->axis.x, uj->axis.y, uj->axis.z);
      if (j.axis.norm() > 0) j.axis.normalize();
      const bool revolute =
          uj->type == urdf::Joint::REVOLUTE || uj->type == urdf::Joint::CONTINUOUS;
      if (uj->type != urdf::Joint::FIXED && !revolute && r.dof() < dof)
        return Error{path + ": joint '" + uj->name +
                     "' is not revolute (prismatic, planar or floating); the arm's controlled "
                     "joints must be revolute or continuous"};
      j.movable = revolute;
      if (uj->type == urdf::Joint::REVOLUTE && uj->limits) {
        j.lower = uj->limits->lower;
        j.upper = uj->limits->upper;
      }
      const int ji = static_cast<int>(r.joints.size());
      if (revolute && r.dof() < dof) {
        j.q_index = r.dof();
        r.controlled.push_back(ji);
      }
      r.joints.push_back(j);
      const auto child = model->getLink(uj->child_link_name);
      if (!child) return Error{path + ": joint '" + uj->name + "' names a missing child link"};
      todo.push_back({child, ji});
    }
  }
  if (r.dof() < dof)
    return Error{path + ": the description has " + std::to_string(r.dof()) +
                 " movable joint(s), the arm needs " + std::to_string(dof) +
                 " (revolute or continuous, from the root link '" + r.links[0].name + "')"};
  return r;
}

}  // namespace camx
