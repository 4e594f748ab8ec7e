#include "render/landscape_view.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "render/plot.h"

namespace camx::render {

namespace {

const Rgba kBlack{0, 0, 0, 1}, kAxis{0.25f, 0.25f, 0.25f, 1}, kContour{0.85f, 0.1f, 0.1f, 1},
    kFloor{0.96f, 0.96f, 0.97f, 1}, kGrid{0.82f, 0.82f, 0.85f, 1};

}  // namespace

std::vector<float> level_set(const std::vector<float>& v, int nx, int ny, float level) {
  std::vector<float> seg;
  auto at = [&](int i, int j) { return v[static_cast<size_t>(j) * nx + i] - level; };
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      // corners counter-clockwise: (i,j) (i+1,j) (i+1,j+1) (i,j+1)
      const float c[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
      const float cx[4] = {0, 1, 1, 0}, cy[4] = {0, 0, 1, 1};
      float px[4], py[4];
      int n = 0;
      for (int e = 0; e < 4; ++e) {
        const int a = e, b = (e + 1) % 4;
        if ((c[a] > 0) != (c[b] > 0)) {
          const float t = c[a] / (c[a] - c[b]);
          px[n] = static_cast<float>(i) + cx[a] + t * (cx[b] - cx[a]);
          py[n] = static_cast<float>(j) + cy[a] + t * (cy[b] - cy[a]);
          ++n;
        }
      }
      if (n == 2) {
        seg.insert(seg.end(), {px[0], py[0], px[1], py[1]});
      } else if (n == 4) {
        // a saddle: when the centre has corner 0's sign, corners 0 and 2 connect through it
        // and the contour cuts off corners 1 (edges 0, 1) and 3 (edges 2, 3); else the reverse
        const float centre = (c[0] + c[1] + c[2] + c[3]) / 4;
        if ((centre > 0) == (c[0] > 0)) {
          seg.insert(seg.end(), {px[0], py[0], px[1], py[1], px[2], py[2], px[3], py[3]});
        } else {
          seg.insert(seg.end(), {px[0], py[0], px[3], py[3], px[1], py[1], px[2], py[2]});
        }
      }
    }
  return seg;
}

void colour_bar(Scene& s, float bx, float by0, float by1, float bw, float lo, float hi, float fs,
                const std::string& label, const float* mark) {
  const int strips = 96;
  for (int k = 0; k < strips; ++k) {
    const float t0 = static_cast<float>(k) / strips, t1 = static_cast<float>(k + 1) / strips;
    s.rect(bx, by1 - (by1 - by0) * t1, bw, (by1 - by0) * (t1 - t0) + 0.5f, viridis((t0 + t1) / 2));
  }
  s.rect_outline(bx, by0, bw, by1 - by0, 1.0f, kAxis);
  const std::vector<double> bt = nice_ticks(lo, hi, 5);
  const double bs = bt.size() > 1 ? bt[1] - bt[0] : 1;
  auto bar_y = [&](double v) {
    return by1 - static_cast<float>((v - lo) / std::max(1e-12f, hi - lo)) * (by1 - by0);
  };
  for (double v : bt) {
    if (v < lo - 1e-9 || v > hi + 1e-9) continue;
    s.line(bx + bw, bar_y(v), bx + bw + fs * 0.3f, bar_y(v), 1.0f, kAxis);
    s.text(bx + bw + fs * 0.45f, bar_y(v), tick_label(v, bs), fs * 0.8f, kBlack, HAlign::kLeft,
           VAlign::kMiddle);
  }
  if (mark) s.line(bx - fs * 0.3f, bar_y(*mark), bx + bw + fs * 0.3f, bar_y(*mark), 2.5f, kContour);
  s.text(bx + bw / 2, by0 - fs * 0.6f, label, fs * 1.1f, kBlack, HAlign::kCenter, VAlign::kBottom);
}

namespace {

// where the landscape's grid and values stand in the box: x and y span [-1, 1], phi the height
struct Box {
  const Landscape& L;
  LandscapeGeometry geo;
  float X(float i) const { return -1.0f + 2.0f * i / static_cast<float>(L.nx - 1); }
  float Y(float j) const { return -1.0f + 2.0f * j / static_cast<float>(L.ny - 1); }
  float Z(float phi) const { return geo.z(phi); }
};

// the camera: a fixed direction, backed off until the box and its labels fit the frame left of
// the colour bar and below the title
void place_camera(float W, float H, float fs, float zh, Scene& s) {
  const Eigen::Vector3f target(0.0f, 0.0f, zh * 0.4f),
      dir = Eigen::Vector3f(0.62f, -0.75f, 0.62f).normalized();
  const float fx0 = fs * 5.0f, fx1 = W - fs * 10.0f, fy0 = fs * 5.0f, fy1 = H - fs * 4.5f;
  for (float dist = 3.0f;; dist *= 1.05f) {
    s.look_at(target + dist * dir, target, {0, 0, 1}, 30.0f, 0.1f, 100.0f);
    // centre the box horizontally in the free band
    float mnx = 1e9f, mxx = -1e9f, mny = 1e9f, mxy = -1e9f;
    for (float cx : {-1.2f, 1.2f})
      for (float cy : {-1.2f, 1.2f})
        for (float cz : {0.0f, zh}) {
          float x, y, d;
          s.project({cx, cy, cz}, x, y, d);
          mnx = std::min(mnx, x), mxx = std::max(mxx, x), mny = std::min(mny, y),
          mxy = std::max(mxy, y);
        }
    Eigen::Matrix4f shift = Eigen::Matrix4f::Identity();
    shift(0, 3) = ((fx0 + fx1) / 2 - (mnx + mxx) / 2) * 2.0f / W;
    shift(1, 3) = -((fy0 + fy1) / 2 - (mny + mxy) / 2) * 2.0f / H;
    s.world_to_clip = shift * s.world_to_clip;
    if ((mxx - mnx <= fx1 - fx0 && mxy - mny <= fy1 - fy0) || dist > 40.0f) break;
  }
  s.light = Eigen::Vector3f(0.4f, -0.6f, 1.0f);
}

// the floor with its grid and the level set, the surface with per-vertex normals, the level set
// on the surface
void draw_surface(const Box& box, const LandscapeLabels& lab, Scene& s) {
  const Landscape& L = box.L;
  auto X = [&](float i) { return box.X(i); };
  auto Y = [&](float j) { return box.Y(j); };
  auto Z = [&](float phi) { return box.Z(phi); };
  auto color = [&](float phi) { return viridis((phi - L.min) / std::max(1e-12f, L.max - L.min)); };
  // floor with a light grid, drawn first (depth tested)
  {
    const Eigen::Vector3f n(0, 0, 1);
    s.lit_triangle({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, n, n, n, kFloor, kFloor, kFloor);
    s.lit_triangle({-1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, n, n, n, kFloor, kFloor, kFloor);
  }
  for (int k = 1; k < 10; ++k) {
    const float t = -1.0f + 0.2f * k;
    s.line3({t, -1, 0.002f}, {t, 1, 0.002f}, 1.0f, kGrid);
    s.line3({-1, t, 0.002f}, {1, t, 0.002f}, 1.0f, kGrid);
  }
  // the level set on the floor
  const std::vector<float> seg = level_set(L.phi, L.nx, L.ny, lab.level);
  for (size_t k = 0; k + 3 < seg.size(); k += 4)
    s.line3({X(seg[k]), Y(seg[k + 1]), 0.004f}, {X(seg[k + 2]), Y(seg[k + 3]), 0.004f}, 2.5f,
            kContour);

  // the surface: per-vertex normals from central differences
  const int nx = L.nx, ny = L.ny;
  auto P = [&](int i, int j) {
    return Eigen::Vector3f(X(static_cast<float>(i)), Y(static_cast<float>(j)),
                           Z(L.phi[static_cast<size_t>(j) * nx + i]));
  };
  std::vector<Eigen::Vector3f> pos(static_cast<size_t>(nx) * ny), nor(pos.size());
  std::vector<Rgba> col(pos.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const size_t k = static_cast<size_t>(j) * nx + i;
      pos[k] = P(i, j);
      const Eigen::Vector3f dx = P(std::min(i + 1, nx - 1), j) - P(std::max(i - 1, 0), j);
      const Eigen::Vector3f dy = P(i, std::min(j + 1, ny - 1)) - P(i, std::max(j - 1, 0));
      nor[k] = dx.cross(dy).normalized();
      col[k] = color(L.phi[k]);
    }
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const size_t a = static_cast<size_t>(j) * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
      s.lit_triangle(pos[a], pos[b], pos[c], nor[a], nor[b], nor[c], col[a], col[b], col[c]);
      s.lit_triangle(pos[a], pos[c], pos[d], nor[a], nor[c], nor[d], col[a], col[c], col[d]);
    }
  // the level set on the surface, lifted a little so the surface does not hide it
  for (size_t k = 0; k + 3 < seg.size(); k += 4)
    s.line3({X(seg[k]), Y(seg[k + 1]), Z(lab.level) + 0.012f},
            {X(seg[k + 2]), Y(seg[k + 3]), Z(lab.level) + 0.012f}, 3.0f, kContour);
}

// the floor's front and right edges with ticks, a vertical phi axis at the back left, the labels
void draw_axes(const Box& box, const LandscapeLabels& lab, const std::vector<double>& zt,
               double zstep, float fs, Scene& s) {
  const Landscape& L = box.L;
  const float zh = box.geo.height;
  auto Z = [&](float phi) { return box.Z(phi); };
  // axes: the floor's front and right edges with ticks, a vertical phi axis at the back left
  auto text_at = [&](const Eigen::Vector3f& p, const std::string& t, float px, HAlign h, VAlign v) {
    float x, y, d;
    if (s.project(p, x, y, d)) s.text(x, y, t, px, kBlack, h, v);
  };
  s.line3({-1, -1, 0}, {1, -1, 0}, 1.5f, kAxis);
  s.line3({1, -1, 0}, {1, 1, 0}, 1.5f, kAxis);
  // the phi axis stands at the floor corner furthest left in the image
  Eigen::Vector3f zc(-1, -1, 0);
  {
    float best = 1e9f;
    for (float cx : {-1.0f, 1.0f})
      for (float cy : {-1.0f, 1.0f}) {
        float x, y, d;
        if (s.project({cx, cy, 0}, x, y, d) && x < best) best = x, zc = {cx, cy, 0};
      }
  }
  s.line3(zc, zc + Eigen::Vector3f(0, 0, zh), 1.5f, kAxis);
  s.line3({-1, -1, 0}, {-1, 1, 0}, 1.0f, kAxis);
  s.line3({-1, 1, 0}, {1, 1, 0}, 1.0f, kAxis);
  const float xlo = L.xs.front(), xhi = L.xs.back(), ylo = L.ys.front(), yhi = L.ys.back();
  const std::vector<double> xt = nice_ticks(xlo, xhi, 4), yt = nice_ticks(ylo, yhi, 4);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1, ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double v : xt) {
    const float u = -1.0f + 2.0f * static_cast<float>((v - xlo) / (xhi - xlo));
    s.line3({u, -1, 0}, {u, -1.06f, 0}, 1.5f, kAxis);
    text_at({u, -1.12f, 0}, tick_label(v, xs), fs * 0.8f, HAlign::kCenter, VAlign::kTop);
  }
  for (double v : yt) {
    const float u = -1.0f + 2.0f * static_cast<float>((v - ylo) / (yhi - ylo));
    s.line3({1, u, 0}, {1.06f, u, 0}, 1.5f, kAxis);
    text_at({1.12f, u, 0}, tick_label(v, ys), fs * 0.8f, HAlign::kLeft, VAlign::kMiddle);
  }
  for (double v : zt) {
    const float z = Z(static_cast<float>(v));
    const Eigen::Vector3f out(zc.x() * 0.05f, 0, 0);
    s.line3(zc + Eigen::Vector3f(0, 0, z), zc + out + Eigen::Vector3f(0, 0, z), 1.5f, kAxis);
    text_at(zc + 1.6f * out + Eigen::Vector3f(0, 0, z), tick_label(v, zstep), fs * 0.8f,
            HAlign::kRight, VAlign::kMiddle);
  }
  text_at({0, -1.3f, 0}, lab.xlabel, fs, HAlign::kRight, VAlign::kTop);
  text_at({1.3f, 0, 0}, lab.ylabel, fs, HAlign::kLeft, VAlign::kTop);
  text_at(zc + Eigen::Vector3f(0, 0, zh + 0.08f), "\xcf\x86", fs * 1.1f, HAlign::kCenter,
          VAlign::kBottom);
}

}  // namespace

LandscapeGeometry landscape_scene(const Landscape& L, const LandscapeLabels& lab, Renderer& ren,
                                  Scene& s) {
  s = Scene(ren.width(), ren.height());
  const float W = static_cast<float>(ren.width()), H = static_cast<float>(ren.height());
  const float fs = std::clamp(H / 40.0f, 11.0f, 28.0f);

  // phi range: nice ticks covering the data and the level
  const float lo = std::min(L.min, lab.level), hi = std::max(L.max, lab.level);
  const std::vector<double> zt = nice_ticks(lo, hi, 5);
  const double zstep = zt.size() > 1 ? zt[1] - zt[0] : 1.0;
  const float z0 = static_cast<float>(std::min<double>(zt.front(), lo));
  const float z1 = static_cast<float>(std::max<double>(zt.back(), hi));
  const float zh = 1.1f;  // height of the box in world units (x, y span 2)
  const LandscapeGeometry geo{z0, z1, zh};
  const Box box{L, geo};

  place_camera(W, H, fs, zh, s);
  draw_surface(box, lab, s);
  draw_axes(box, lab, zt, zstep, fs, s);

  // colour bar: data range in viridis, the level marked
  const bool marked = lab.level >= L.min && lab.level <= L.max;
  colour_bar(s, W - fs * 6.5f, H * 0.22f, H * 0.78f, fs * 1.3f, L.min, L.max, fs, "\xcf\x86",
             marked ? &lab.level : nullptr);

  // title, subtitle, legend of the contour
  s.text(W / 2, fs * 0.7f, lab.title, fs * 1.2f, kBlack, HAlign::kCenter, VAlign::kTop);
  s.text(W / 2, fs * 2.4f, lab.subtitle, fs * 0.85f, kAxis, HAlign::kCenter, VAlign::kTop);
  s.line(fs, H - fs * 1.2f, fs * 3, H - fs * 1.2f, 3.0f, kContour);
  char level[64];
  std::snprintf(level, sizeof level, "level set \xcf\x86 = %g", static_cast<double>(lab.level));
  s.text(fs * 3.5f, H - fs * 1.2f, level, fs * 0.85f, kBlack, HAlign::kLeft, VAlign::kMiddle);
  return geo;
}

}  // namespace camx::render
