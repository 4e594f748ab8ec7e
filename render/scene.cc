#include "render/scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace camx::render {

namespace {

constexpr float kPi = 3.14159265358979f;

}  // namespace

Rgba hue_color(float hue, float s, float v) {
  const float h = (hue - std::floor(hue)) * 6.0f;
  const int i = static_cast<int>(h) % 6;
  const float f = h - std::floor(h);
  const float p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i) {
    case 0:
      return {v, t, p, 1};
    case 1:
      return {q, v, p, 1};
    case 2:
      return {p, v, t, 1};
    case 3:
      return {p, q, v, 1};
    case 4:
      return {t, p, v, 1};
    default:
      return {v, p, q, 1};
  }
}

Rgba mix(Rgba a, Rgba b, float t) {
  return {a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b),
          a.a + t * (b.a - a.a)};
}

Rgba viridis(float t) {
  // the published stops of viridis at t = 0, 0.1, ..., 1
  static constexpr uint8_t kStops[11][3] = {
      {0x44, 0x01, 0x54}, {0x48, 0x24, 0x75}, {0x41, 0x44, 0x87}, {0x35, 0x5f, 0x8d},
      {0x2a, 0x78, 0x8e}, {0x21, 0x91, 0x8c}, {0x22, 0xa8, 0x84}, {0x44, 0xbf, 0x70},
      {0x7a, 0xd1, 0x51}, {0xbd, 0xdf, 0x26}, {0xfd, 0xe7, 0x25}};
  t = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f) * 10.0f;
  const int i = std::min(9, static_cast<int>(t));
  const float f = t - static_cast<float>(i);
  Rgba c;
  c.r = (kStops[i][0] + f * (kStops[i + 1][0] - kStops[i][0])) / 255.0f;
  c.g = (kStops[i][1] + f * (kStops[i + 1][1] - kStops[i][1])) / 255.0f;
  c.b = (kStops[i][2] + f * (kStops[i + 1][2] - kStops[i][2])) / 255.0f;
  return c;
}

Scene::Scene(int w, int h) : width(w), height(h) {}

void Scene::look_at(const Eigen::Vector3f& e, const Eigen::Vector3f& target,
                    const Eigen::Vector3f& up, float fov_deg, float near, float far) {
  eye = e;
  const Eigen::Vector3f f = (target - e).normalized();
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  view.block<1, 3>(0, 0) = s.transpose();
  view.block<1, 3>(1, 0) = u.transpose();
  view.block<1, 3>(2, 0) = -f.transpose();
  view(0, 3) = -s.dot(e);
  view(1, 3) = -u.dot(e);
  view(2, 3) = f.dot(e);
  const float t = 1.0f / std::tan(fov_deg * kPi / 360.0f);
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  Eigen::Matrix4f proj = Eigen::Matrix4f::Zero();
  proj(0, 0) = t / aspect;
  proj(1, 1) = t;
  proj(2, 2) = (far + near) / (near - far);
  proj(2, 3) = 2 * far * near / (near - far);
  proj(3, 2) = -1;
  world_to_clip = proj * view;
}

bool Scene::project(const Eigen::Vector3f& p, float& x, float& y, float& depth) const {
  const Eigen::Vector4f c = world_to_clip * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
  if (c.w() <= 1e-6f) return false;
  x = (c.x() / c.w() * 0.5f + 0.5f) * static_cast<float>(width);
  y = (0.5f - c.y() / c.w() * 0.5f) * static_cast<float>(height);
  depth = c.z() / c.w();
  return true;
}

Batch& Scene::batch(Batch::Kind kind, bool depth_test, bool translucent) {
  if (batches.empty() || batches.back().kind != kind || batches.back().depth_test != depth_test ||
      batches.back().translucent != translucent) {
    batches.push_back(Batch{kind, depth_test, translucent, {}, {}});
  }
  return batches.back();
}

void Scene::flat(float x, float y, float z, Rgba c, Batch& b) {
  b.v.insert(b.v.end(), {x, y, z, c.r, c.g, c.b, c.a, 0.0f, 0.0f, 1e9f, -1.0f});
}

void Scene::shaped(float x, float y, float z, Rgba c, float lx, float ly, float r_out, float r_in,
                   Batch& b) {
  b.v.insert(b.v.end(), {x, y, z, c.r, c.g, c.b, c.a, lx, ly, r_out, r_in});
}

void Scene::lit(const Eigen::Vector3f& p, const Eigen::Vector3f& n, Rgba c, Batch& b) {
  b.v.insert(b.v.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z(), c.r, c.g, c.b, c.a});
}

void Scene::triangle(float x0, float y0, float x1, float y1, float x2, float y2, Rgba c) {
  Batch& b = batch(Batch::kFlat, false, false);
  flat(x0, y0, 0, c, b);
  flat(x1, y1, 0, c, b);
  flat(x2, y2, 0, c, b);
}

void Scene::rect(float x, float y, float w, float h, Rgba c) {
  triangle(x, y, x + w, y, x + w, y + h, c);
  triangle(x, y, x + w, y + h, x, y + h, c);
}

void Scene::rect_outline(float x, float y, float w, float h, float lw, Rgba c) {
  rect(x, y, w, lw, c);
  rect(x, y + h - lw, w, lw, c);
  rect(x, y + lw, lw, h - 2 * lw, c);
  rect(x + w - lw, y + lw, lw, h - 2 * lw, c);
}

// one quad one pixel larger than the disc; the fragment shader cuts the circle
void Scene::disc_quad(float cx, float cy, float r_in, float r_out, Rgba c) {
  Batch& b = batch(Batch::kFlat, false, false);
  const float e = r_out + 1.0f;
  shaped(cx - e, cy - e, 0, c, -e, -e, r_out, r_in, b);
  shaped(cx + e, cy - e, 0, c, e, -e, r_out, r_in, b);
  shaped(cx + e, cy + e, 0, c, e, e, r_out, r_in, b);
  shaped(cx - e, cy - e, 0, c, -e, -e, r_out, r_in, b);
  shaped(cx + e, cy + e, 0, c, e, e, r_out, r_in, b);
  shaped(cx - e, cy + e, 0, c, -e, e, r_out, r_in, b);
}

void Scene::disc(float cx, float cy, float r, Rgba c) { disc_quad(cx, cy, -1.0f, r, c); }

void Scene::ring(float cx, float cy, float r_in, float r_out, Rgba c) {
  disc_quad(cx, cy, r_in, r_out, c);
}

// a band one pixel wider on each side than the line; coverage falls off across it
void Scene::flat_line(float x0, float y0, float z0, float x1, float y1, float z1, float w, Rgba c,
                      Batch& b) {
  const float dx = x1 - x0, dy = y1 - y0, len = std::hypot(dx, dy);
  if (len <= 1e-6f) return;
  const float hw = w * 0.5f, e = hw + 1.0f;
  const float nx = -dy / len * e, ny = dx / len * e;
  shaped(x0 + nx, y0 + ny, z0, c, 0, e, hw, -1, b);
  shaped(x1 + nx, y1 + ny, z1, c, 0, e, hw, -1, b);
  shaped(x1 - nx, y1 - ny, z1, c, 0, -e, hw, -1, b);
  shaped(x0 + nx, y0 + ny, z0, c, 0, e, hw, -1, b);
  shaped(x1 - nx, y1 - ny, z1, c, 0, -e, hw, -1, b);
  shaped(x0 - nx, y0 - ny, z0, c, 0, -e, hw, -1, b);
}

void Scene::line(float x0, float y0, float x1, float y1, float w, Rgba c) {
  flat_line(x0, y0, 0, x1, y1, 0, w, c, batch(Batch::kFlat, false, false));
}

void Scene::polyline(const float* xy, int n, float w, Rgba c) {
  for (int i = 0; i + 1 < n; ++i)
    line(xy[2 * i], xy[2 * i + 1], xy[2 * i + 2], xy[2 * i + 3], w, c);
  if (w > 2.0f)
    for (int i = 1; i + 1 < n; ++i) disc(xy[2 * i], xy[2 * i + 1], w * 0.5f, c);
}

void Scene::arrow(float x0, float y0, float x1, float y1, float w, float head, Rgba c) {
  const float dx = x1 - x0, dy = y1 - y0, len = std::hypot(dx, dy);
  if (len <= 1e-6f) return;
  const float ux = dx / len, uy = dy / len;
  const float hl = std::min(head, len);
  const float bx = x1 - ux * hl, by = y1 - uy * hl;
  line(x0, y0, bx, by, w, c);
  triangle(x1, y1, bx - uy * hl * 0.5f, by + ux * hl * 0.5f, bx + uy * hl * 0.5f,
           by - ux * hl * 0.5f, c);
}

void Scene::text(float x, float y, std::string s, float px, Rgba c, HAlign h, VAlign v,
                 bool vertical) {
  texts.push_back(TextItem{x, y, std::move(s), px, c, h, v, vertical});
}

void Scene::line3(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float w, Rgba c) {
  float x0, y0, z0, x1, y1, z1;
  if (!project(a, x0, y0, z0) || !project(b, x1, y1, z1)) return;
  flat_line(x0, y0, z0, x1, y1, z1, w, c, batch(Batch::kFlat, true, c.a < 1.0f));
}

void Scene::lit_triangle(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
                         const Eigen::Vector3f& p2, const Eigen::Vector3f& n0,
                         const Eigen::Vector3f& n1, const Eigen::Vector3f& n2, Rgba c0, Rgba c1,
                         Rgba c2) {
  Batch& b = batch(Batch::kLit, true, c0.a < 1.0f);
  lit(p0, n0, c0, b);
  lit(p1, n1, c1, b);
  lit(p2, n2, c2, b);
}

void Scene::mesh(const float* vertices, const float* normals, int n, const uint32_t* tri, int t,
                 const Eigen::Matrix4f& m, Rgba c) {
  Batch& b = batch(Batch::kLit, true, c.a < 1.0f);
  const Eigen::Matrix3f r = m.block<3, 3>(0, 0);
  const Eigen::Vector3f o = m.block<3, 1>(0, 3);
  // every vertex once (shared by ~6 triangles), then the triangles copy their vertices
  thread_local std::vector<float> moved;
  moved.resize(static_cast<size_t>(n) * Batch::kLitFloats);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p = r * Eigen::Map<const Eigen::Vector3f>(vertices + 3 * i) + o;
    const Eigen::Vector3f nn = r * Eigen::Map<const Eigen::Vector3f>(normals + 3 * i);
    float* d = moved.data() + static_cast<size_t>(i) * Batch::kLitFloats;
    d[0] = p.x(), d[1] = p.y(), d[2] = p.z(), d[3] = nn.x(), d[4] = nn.y(), d[5] = nn.z();
    d[6] = c.r, d[7] = c.g, d[8] = c.b, d[9] = c.a;
  }
  size_t at = b.v.size();
  b.v.resize(at + static_cast<size_t>(t) * 3 * Batch::kLitFloats);
  for (int k = 0; k < t * 3; ++k) {
    const uint32_t i = tri[k];
    if (i >= static_cast<uint32_t>(n)) continue;
    std::copy_n(moved.data() + static_cast<size_t>(i) * Batch::kLitFloats, Batch::kLitFloats,
                b.v.data() + at);
    at += Batch::kLitFloats;
  }
  b.v.resize(at);
}

void Scene::mesh_instance(const MeshRef& mesh, const Eigen::Matrix4f& transform, Rgba c) {
  batch(Batch::kInstances, true, c.a < 1.0f).instances.push_back({mesh, transform, c});
}

void Scene::cylinder(const Eigen::Vector3f& base, const Eigen::Vector3f& axis, float radius, Rgba c,
                     int segments) {
  const Eigen::Vector3f a = axis.normalized();
  const Eigen::Vector3f u = a.unitOrthogonal(), w = a.cross(u);
  const Eigen::Vector3f top = base + axis;
  for (int i = 0; i < segments; ++i) {
    const float t0 = 2 * kPi * i / segments, t1 = 2 * kPi * (i + 1) / segments;
    const Eigen::Vector3f d0 = std::cos(t0) * u + std::sin(t0) * w;
    const Eigen::Vector3f d1 = std::cos(t1) * u + std::sin(t1) * w;
    const Eigen::Vector3f b0 = base + radius * d0, b1 = base + radius * d1;
    const Eigen::Vector3f q0 = top + radius * d0, q1 = top + radius * d1;
    lit_triangle(b0, b1, q1, d0, d1, d1, c, c, c);
    lit_triangle(b0, q1, q0, d0, d1, d0, c, c, c);
    lit_triangle(top, q0, q1, a, a, a, c, c, c);
    lit_triangle(base, b1, b0, -a, -a, -a, c, c, c);
  }
}

void Scene::sphere(const Eigen::Vector3f& center, float radius, Rgba c, int segments) {
  const int rings = std::max(4, segments / 2);
  auto point = [&](int i, int j) {
    const float th = kPi * i / rings, ph = 2 * kPi * j / segments;
    return Eigen::Vector3f(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const Eigen::Vector3f a = point(i, j), b = point(i + 1, j), d = point(i, j + 1),
                            e = point(i + 1, j + 1);
      lit_triangle(center + radius * a, center + radius * b, center + radius * e, a, b, e, c, c, c);
      lit_triangle(center + radius * a, center + radius * e, center + radius * d, a, e, d, c, c, c);
    }
}

void Scene::box(const Eigen::Vector3f& center, const Eigen::Vector3f& half,
                const Eigen::Matrix3f& rot, Rgba c) {
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = static_cast<float>(sign);
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Eigen::Vector3f q[4];
      const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p = Eigen::Vector3f::Zero();
        p[axis] = sign * half[axis];
        p[u] = su[k] * half[u];
        p[v] = sv[k] * half[v] * static_cast<float>(sign);
        q[k] = center + rot * p;
      }
      const Eigen::Vector3f wn = rot * n;
      lit_triangle(q[0], q[1], q[2], wn, wn, wn, c, c, c);
      lit_triangle(q[0], q[2], q[3], wn, wn, wn, c, c, c);
    }
}

}  // namespace camx::render
