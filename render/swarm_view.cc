#include "render/swarm_view.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>

#include "envs/registry.h"
#include "render/video.h"

namespace camx::render {

namespace {

constexpr float kAgentRadius = 0.15f, kObstacleRadius = 0.15f, kGoalRadius = 0.3f;
const Rgba kObstacle{0.11f, 0.20f, 0.50f, 1}, kBlack{0, 0, 0, 1}, kWhite{1, 1, 1, 1},
    kCollision{0.90f, 0.05f, 0.05f, 1}, kBorder{0.55f, 0.55f, 0.55f, 1};

// how a trace's env is drawn (traces of an env camx does not know: by their dimensions)
EnvView view_of(const EpisodeTrace& t, const std::string& env) {
  const Env* e = find_env(env);
  if (e) return e->spec().view;
  return t.pos_dim == 3 ? EnvView::kVolume : EnvView::kPlanar;
}

// the state variable holding the heading of an env's agents ("theta"), -1 for none
int heading_var(const std::string& env) {
  const Env* e = find_env(env);
  if (!e) return -1;
  const auto& names = e->spec().state_names;
  const auto it = std::find(names.begin(), names.end(), "theta");
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

// the title line: env, method, step, agents, safety so far (the metric's rule over states
// 0 .. k)
void title_line(const TraceFile& f, int k, const FrameOptions& o, float title_h, Scene& s) {
  const EpisodeTrace& t = f.trace;
  const int N = t.n_agents, K = t.states();
  int64_t collisions = 0;
  for (size_t q = 0; q < static_cast<size_t>(k + 1) * N; ++q) collisions += t.danger[q] ? 1 : 0;
  const double safety = 1.0 - static_cast<double>(collisions) / (static_cast<double>(k + 1) * N);
  char title[256];
  std::snprintf(title, sizeof title,
                "%s \xc2\xb7 %s \xc2\xb7 step %d/%d \xc2\xb7 %d agents \xc2\xb7 safety so far %.4f",
                f.info.env.c_str(), f.info.method.empty() ? "?" : f.info.method.c_str(), k, K - 1,
                N, safety);
  s.text(static_cast<float>(o.width) / 2, title_h * 0.55f, title, title_h * 0.55f, kBlack,
         HAlign::kCenter, VAlign::kMiddle);
}

// a near top-down 3-D view (drone): obstacles as vertical cylinders, agents as spheres in
// their hues, goals as translucent spheres, agents in danger ringed in red
void swarm_frame_3d(const TraceFile& f, int k, const FrameOptions& o, Scene& s) {
  const EpisodeTrace& t = f.trace;
  const int N = t.n_agents, S = t.state_dim;
  const float title_h = std::max(24.0f, static_cast<float>(o.height) * 0.06f);
  const float L = t.map_size, height = 2.2f;
  const Eigen::Vector3f centre(L / 2, L / 2, 0.6f);
  // looking down from the south, 20 degrees off vertical, far enough to hold the map
  const float fov = 35.0f, tilt = 20.0f * 3.14159265f / 180.0f;
  const float dist = 0.62f * L / std::tan(fov * 3.14159265f / 360.0f) + 2.0f;
  s.look_at(centre + dist * Eigen::Vector3f(0, -std::sin(tilt), std::cos(tilt)), centre, {0, 1, 0},
            fov, 0.1f, 4 * dist + 10);
  s.light = Eigen::Vector3f(0.3f, -0.4f, 1.0f);
  // the floor
  const Eigen::Vector3f up(0, 0, 1);
  const Rgba floor{0.97f, 0.97f, 0.97f, 1};
  s.lit_triangle({0, 0, 0}, {L, 0, 0}, {L, L, 0}, up, up, up, floor, floor, floor);
  s.lit_triangle({0, 0, 0}, {L, L, 0}, {0, L, 0}, up, up, up, floor, floor, floor);
  const int seg = N > 128 ? 8 : 16;
  for (int j = 0; j < t.n_obstacles; ++j)
    s.cylinder({t.obstacle[j], t.obstacle[static_cast<size_t>(t.n_obstacles) + j], 0},
               {0, 0, height}, kObstacleRadius, kObstacle, seg);
  const float* x = t.state.data() + static_cast<size_t>(k) * S * N;
  const uint8_t* danger = t.danger.data() + static_cast<size_t>(k) * N;
  for (int i = 0; i < N; ++i) {
    const Rgba c = hue_color(static_cast<float>(i) / static_cast<float>(N));
    s.sphere({x[i], x[N + i], x[2 * N + i]}, kAgentRadius, c, seg);
    if (danger[i])
      s.sphere({x[i], x[N + i], x[2 * N + i]}, kAgentRadius * 1.7f, {0.9f, 0.05f, 0.05f, 0.45f},
               seg);
  }
  // translucent goals last, over the opaque scene
  for (int i = 0; i < (t.chase ? 0 : N); ++i) {
    Rgba c = mix(hue_color(static_cast<float>(i) / static_cast<float>(N)), kWhite, 0.4f);
    c.a = 0.35f;
    s.sphere(
        {t.goal[i], t.goal[static_cast<size_t>(N) + i], t.goal[static_cast<size_t>(2 * N) + i]},
        kGoalRadius, c, seg);
  }
  title_line(f, k, o, title_h, s);
}

// the end effector: ee_link, else tool0, else the last link
int effector_link(const Robot& r) {
  for (const char* name : {"ee_link", "tool0"})
    for (size_t l = 0; l < r.links.size(); ++l)
      if (r.links[l].name == name) return static_cast<int>(l);
  return static_cast<int>(r.links.size()) - 1;
}

// A mesh for drawing at video resolution: vertices clustered on a grid of `cell` (their mean
// position and normal), triangles that collapse dropped. At the UR5 camera a pixel spans about
// 2.3 mm, so a 3 mm grid changes no silhouette by more than a pixel and cuts the reference
// meshes' triangles several-fold. Cached per mesh (the cache holds the mesh, so its address
// stays its own).
std::shared_ptr<const MeshData> drawing_mesh(const std::shared_ptr<const MeshData>& m, float cell) {
  static std::mutex mu;
  static std::map<const MeshData*,
                  std::pair<std::shared_ptr<const MeshData>, std::shared_ptr<const MeshData>>>
      cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(m.get());
  if (it != cache.end()) return it->second.second;
  auto out = std::make_shared<MeshData>();
  if (m->triangle_count() < 2000) {
    *out = *m;
  } else {
    std::map<std::array<int64_t, 3>, uint32_t> ids;
    std::vector<uint32_t> remap(m->vertex_count());
    std::vector<double> sum;  // (clusters x 7): position, normal, count
    for (int i = 0; i < m->vertex_count(); ++i) {
      const float* p = m->vertices.data() + 3 * i;
      const std::array<int64_t, 3> key = {static_cast<int64_t>(std::floor(p[0] / cell)),
                                          static_cast<int64_t>(std::floor(p[1] / cell)),
                                          static_cast<int64_t>(std::floor(p[2] / cell))};
      auto [pos, added] = ids.try_emplace(key, static_cast<uint32_t>(ids.size()));
      if (added) sum.resize(sum.size() + 7, 0.0);
      remap[i] = pos->second;
      double* c = sum.data() + static_cast<size_t>(pos->second) * 7;
      for (int k = 0; k < 3; ++k) {
        c[k] += p[k];
        c[3 + k] += m->normals[3 * i + k];
      }
      c[6] += 1;
    }
    const size_t n = ids.size();
    out->vertices.resize(3 * n);
    out->normals.resize(3 * n);
    for (size_t v = 0; v < n; ++v) {
      const double* c = sum.data() + v * 7;
      const double len = std::max(1e-12, std::sqrt(c[3] * c[3] + c[4] * c[4] + c[5] * c[5]));
      for (int k = 0; k < 3; ++k) {
        out->vertices[3 * v + k] = static_cast<float>(c[k] / c[6]);
        out->normals[3 * v + k] = static_cast<float>(c[3 + k] / len);
      }
    }
    for (int t = 0; t < m->triangle_count(); ++t) {
      const uint32_t a = remap[m->triangles[3 * t]], b = remap[m->triangles[3 * t + 1]],
                     c = remap[m->triangles[3 * t + 2]];
      if (a != b && b != c && a != c) out->triangles.insert(out->triangles.end(), {a, b, c});
    }
    // normals of the new surface: area-weighted face normals (averaging the old vertex normals
    // across a cluster smears them over edges)
    std::vector<Eigen::Vector3f> acc(n, Eigen::Vector3f::Zero());
    auto vert = [&](uint32_t i) {
      return Eigen::Map<const Eigen::Vector3f>(out->vertices.data() + 3 * i);
    };
    for (size_t t = 0; t + 2 < out->triangles.size(); t += 3) {
      const uint32_t a = out->triangles[t], b = out->triangles[t + 1], c = out->triangles[t + 2];
      const Eigen::Vector3f fn = (vert(b) - vert(a)).cross(vert(c) - vert(a));
      acc[a] += fn, acc[b] += fn, acc[c] += fn;
    }
    for (size_t v = 0; v < n; ++v) {
      const Eigen::Vector3f nn = acc[v].norm() > 0 ? acc[v].normalized() : Eigen::Vector3f::UnitZ();
      for (int k = 0; k < 3; ++k) out->normals[3 * v + k] = nn[k];
    }
  }
  cache.emplace(m.get(), std::pair{m, out});
  return out;
}

// the description the env draws by default (its built-in one)
std::shared_ptr<const Robot> env_arm(const std::string& env) {
  const Env* e = find_env(env);
  return e ? env_robot(*e) : nullptr;
}

void arm_frame(const TraceFile& f, int k, const FrameOptions& o, Scene& s) {
  const EpisodeTrace& t = f.trace;
  const int N = t.n_agents, D = t.state_dim;
  const float title_h = std::max(24.0f, static_cast<float>(o.height) * 0.06f);
  const std::shared_ptr<const Robot> drawn = o.robot ? o.robot : env_arm(f.info.env);
  const Robot* robot = drawn.get();
  // the paper's camera: PyBullet's yaw / pitch convention with z up
  const float d2r = 3.14159265f / 180.0f, dist = 1.1f, yaw = 12.0f * d2r, pitch = -37.6f * d2r;
  const Eigen::Vector3f target(0, 0, 0.7f);
  const Eigen::Vector3f eye =
      target + dist * Eigen::Vector3f(std::cos(pitch) * std::sin(yaw),
                                      -std::cos(pitch) * std::cos(yaw), -std::sin(pitch));
  s.look_at(eye, target, {0, 0, 1}, 75.0f, 0.05f, 20.0f);
  s.light = Eigen::Vector3f(0.4f, -0.6f, 1.0f);
  const Rgba cube{0.86f, 0.6f, 0.3f, 1};
  const Env* env = find_env(f.info.env);
  const ArmFixtures* fixtures = env ? env_fixtures(*env) : nullptr;
  if (fixtures)
    for (const ArmBox& b : fixtures->boxes)
      s.box(b.center.cast<float>(), b.half.cast<float>(), Eigen::Matrix3f::Identity(), cube);
  if (!robot || !fixtures) {
    title_line(f, k, o, title_h, s);
    return;
  }
  const int ee = effector_link(*robot);
  std::vector<Eigen::Isometry3d> poses(robot->links.size());
  const int slots = static_cast<int>(fixtures->bases.size());
  auto slot = [&](int i) { return i < static_cast<int>(t.slot.size()) ? t.slot[i] : i % slots; };
  // hues between red and each other, so that the red of a collision stands out
  auto arm_hue = [&](int i) { return hue_color((slot(i) + 0.5f) / slots); };
  auto pose_at = [&](int i, int state, const float* goal) {
    double q[8];  // (dof <= 8)
    for (int c = 0; c < fixtures->dof; ++c)
      q[c] = goal ? goal[static_cast<size_t>(c) * N + i]
                  : t.state[(static_cast<size_t>(state) * D + c) * N + i];
    robot->link_poses(fixtures->bases[slot(i)], q, poses.data());
  };
  const uint8_t* danger = t.danger.data() + static_cast<size_t>(k) * N;
  for (int i = 0; i < N; ++i) {
    // the end effector's path up to this state, then the arm
    std::vector<Eigen::Vector3f> path;
    for (int q = 0; q <= k; ++q) {
      pose_at(i, q, nullptr);
      path.push_back(poses[ee].translation().cast<float>());
    }
    for (size_t p = 1; p < path.size(); ++p) s.line3(path[p - 1], path[p], 3.0f, arm_hue(i));
    pose_at(i, k, nullptr);
    for (size_t l = 0; l < robot->links.size(); ++l)
      for (const RobotShape& v : robot->links[l].visual) {
        // the arm's hue, lightened or darkened by the link's material
        Rgba c = mix(arm_hue(i), {v.rgba[0], v.rgba[1], v.rgba[2], 1}, 0.4f);
        if (danger[i]) c = mix(c, kCollision, 0.65f);
        const Eigen::Isometry3d w = poses[l] * v.origin;
        const Eigen::Matrix4f m = w.matrix().cast<float>();
        switch (v.kind) {
          case RobotShape::kBox:
            s.box(w.translation().cast<float>(), (0.5 * v.size).cast<float>(),
                  w.linear().cast<float>(), c);
            break;
          case RobotShape::kCylinder:
            s.cylinder((w * Eigen::Vector3d(0, 0, -v.size.z() / 2)).cast<float>(),
                       (w.linear() * Eigen::Vector3d(0, 0, v.size.z())).cast<float>(),
                       static_cast<float>(v.size.x()), c);
            break;
          case RobotShape::kSphere:
            s.sphere(w.translation().cast<float>(), static_cast<float>(v.size.x()), c);
            break;
          case RobotShape::kMesh: {
            const std::shared_ptr<const MeshData> drawn = drawing_mesh(v.mesh, 0.003f);
            const MeshData& md = *drawn;
            s.mesh_instance({&md, md.vertices.data(), md.normals.data(), md.vertex_count(),
                             md.triangles.data(), md.triangle_count()},
                            m, c);
            break;
          }
        }
      }
  }
  // the plane z = 0, translucent: there is no ground (SPEC), arms may reach below it
  const Eigen::Vector3f up(0, 0, 1);
  const Rgba floor{0.80f, 0.80f, 0.83f, 0.55f};
  const float fx0 = -2.0f, fx1 = 1.4f, fy0 = -1.2f, fy1 = 2.0f;
  s.lit_triangle({fx0, fy0, 0}, {fx1, fy0, 0}, {fx1, fy1, 0}, up, up, up, floor, floor, floor);
  s.lit_triangle({fx0, fy0, 0}, {fx1, fy1, 0}, {fx0, fy1, 0}, up, up, up, floor, floor, floor);
  // translucent goals (the end effector at the goal configuration) over the opaque scene
  for (int i = 0; i < (t.chase ? 0 : N); ++i) {
    pose_at(i, 0, t.goal.data());
    Rgba c = mix(arm_hue(i), kWhite, 0.3f);
    c.a = 0.45f;
    s.sphere(poses[ee].translation().cast<float>(), 0.035f, c);
  }
  title_line(f, k, o, title_h, s);
}

}  // namespace

Status check_frame_options(const FrameOptions& o) {
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192 || o.width % 2 ||
      o.height % 2)
    return Error{"--width and --height must be even and in [16, 8192], got " +
                 std::to_string(o.width) + "x" + std::to_string(o.height)};
  if (o.fps < 1 || o.fps > 240)
    return Error{"--fps must be in [1, 240], got " + std::to_string(o.fps)};
  if (o.trail < 0) return Error{"--trail must be >= 0, got " + std::to_string(o.trail)};
  return Ok{};
}

void swarm_frame(const TraceFile& f, int k, const FrameOptions& o, Scene& s) {
  const EpisodeTrace& t = f.trace;
  const int N = t.n_agents, S = t.state_dim, K = t.states();
  k = std::clamp(k, 0, K - 1);
  s = Scene(o.width, o.height);
  s.background = kWhite;
  const EnvView view = view_of(t, f.info.env);
  if (view == EnvView::kArms) return arm_frame(f, k, o, s);
  if (view == EnvView::kVolume && !o.top_down) return swarm_frame_3d(f, k, o, s);

  // the map [0, size]^2 fitted below the title band, y up
  const float title_h = std::max(24.0f, static_cast<float>(o.height) * 0.06f);
  const float margin = std::max(6.0f, static_cast<float>(o.height) * 0.015f);
  const float avail_w = static_cast<float>(o.width) - 2 * margin;
  const float avail_h = static_cast<float>(o.height) - title_h - 2 * margin;
  const float scale = std::min(avail_w, avail_h) / t.map_size;
  const float ox = (static_cast<float>(o.width) - scale * t.map_size) / 2;
  const float oy = title_h + margin + (avail_h - scale * t.map_size) / 2;
  auto sx = [&](float x) { return ox + x * scale; };
  auto sy = [&](float y) { return oy + (t.map_size - y) * scale; };
  auto px = [&](float r, float min_px) { return std::max(r * scale, min_px); };

  s.rect_outline(sx(0) - 1, sy(t.map_size) - 1, scale * t.map_size + 2, scale * t.map_size + 2,
                 1.0f, kBorder);

  const float* x = t.state.data() + static_cast<size_t>(k) * S * N;
  const float* y = x + N;
  auto agent_color = [&](int i) {
    return hue_color(static_cast<float>(i) / static_cast<float>(N));
  };

  // goals underneath everything (in the chasing game the goals are the chased agents)
  for (int i = 0; i < (t.chase ? 0 : N); ++i)
    s.disc(sx(t.goal[i]), sy(t.goal[static_cast<size_t>(N) + i]), px(kGoalRadius, 2.0f),
           mix(agent_color(i), kWhite, 0.72f));

  // obstacles
  const float rim = std::max(1.0f, 0.02f * scale);
  for (int j = 0; j < t.n_obstacles; ++j) {
    const float cx = sx(t.obstacle[j]), cy = sy(t.obstacle[static_cast<size_t>(t.n_obstacles) + j]);
    s.disc(cx, cy, px(kObstacleRadius, 1.5f), kBlack);
    s.disc(cx, cy, px(kObstacleRadius, 1.5f) - rim, kObstacle);
  }

  // trails of the last states
  if (o.trail > 0 && k > 0) {
    const int first = std::max(0, k - o.trail);
    std::vector<float> pts;
    for (int i = 0; i < N; ++i) {
      pts.clear();
      for (int q = first; q <= k; ++q) {
        const float* xq = t.state.data() + static_cast<size_t>(q) * S * N;
        pts.push_back(sx(xq[i]));
        pts.push_back(sy(xq[N + i]));
      }
      s.polyline(pts.data(), static_cast<int>(pts.size() / 2), std::max(1.0f, 0.04f * scale),
                 mix(agent_color(i), kWhite, 0.35f));
    }
  }

  // agents, heading arrows, collisions
  const int hv = heading_var(f.info.env);
  const uint8_t* danger = t.danger.data() + static_cast<size_t>(k) * N;
  const float r = px(kAgentRadius, 2.0f);
  for (int i = 0; i < N; ++i) {
    const float cx = sx(x[i]), cy = sy(y[i]);
    if (danger[i])
      s.ring(cx, cy, r + std::max(1.0f, 0.03f * scale), r + std::max(2.5f, 0.09f * scale),
             kCollision);
    s.disc(cx, cy, r, kBlack);
    s.disc(cx, cy, r - rim, agent_color(i));
    if (hv >= 0) {
      const float th = x[static_cast<size_t>(hv) * N + i];
      const float len = r * 1.35f;
      s.arrow(cx, cy, cx + len * std::cos(th), cy - len * std::sin(th),
              std::max(1.0f, 0.025f * scale), std::max(3.0f, r * 0.55f), kBlack);
    }
  }

  title_line(f, k, o, title_h, s);
}

namespace {

Status each_frame(const TraceFile& f, const FrameOptions& o,
                  const std::function<Status(const Image&, int)>& sink,
                  const std::function<void(int, int)>& progress, int first = 0, int last = -1) {
  // discs and lines carry their own anti-aliasing; top-down frames need no multisampling, the
  // arms' lit meshes do
  auto r =
      Renderer::create(o.width, o.height, view_of(f.trace, f.info.env) == EnvView::kArms ? 4 : 0);
  if (!r) return r.error();
  Scene scene(o.width, o.height);
  Image img;
  const int K = f.trace.states();
  const int lo = std::clamp(first, 0, K - 1), hi = last < 0 ? K - 1 : std::clamp(last, lo, K - 1);
  for (int k = lo; k <= hi; ++k) {
    swarm_frame(f, k, o, scene);
    (*r)->render(scene, img);
    if (Status st = sink(img, k); !st) return st;
    if (progress) progress(k - lo + 1, hi - lo + 1);
  }
  return Ok{};
}

}  // namespace

Status write_swarm_video(const TraceFile& f, const std::string& path, const FrameOptions& o,
                         const std::function<void(int, int)>& progress) {
  auto v = VideoWriter::open(path, o.width, o.height, o.fps);
  if (!v) return v.error();
  Status st = each_frame(
      f, o, [&](const Image& img, int) { return (*v)->add(img); }, progress);
  if (!st) return st;
  return (*v)->close();
}

Status write_swarm_frames(const TraceFile& f, const std::string& dir, const FrameOptions& o,
                          const std::function<void(int, int)>& progress, int first, int last) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{"cannot create the frame directory " + dir + ": " + ec.message()};
  return each_frame(
      f, o,
      [&](const Image& img, int k) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05d.png", k);
        return write_png(img, (std::filesystem::path(dir) / name).string());
      },
      progress, first, last);
}

}  // namespace camx::render
