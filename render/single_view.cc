#include "render/single_view.h"

#include <algorithm>
#include <cmath>

#include "render/landscape_view.h"
#include "render/plot.h"

namespace camx::render {

namespace {

const Rgba kBlack{0, 0, 0, 1}, kAxis{0.25f, 0.25f, 0.25f, 1}, kWhite{1, 1, 1, 1},
    kContour{0.9f, 0.1f, 0.1f, 1}, kPath{1.0f, 0.35f, 0.1f, 1};

}  // namespace

std::vector<MapPanelBox> single_maps_scene(const SingleMaps& m, const SingleWorld& w,
                                           const SingleEpisode* traj, const SingleMapsLabels& lab,
                                           Scene& s) {
  const float W = static_cast<float>(s.width), H = static_cast<float>(s.height);
  const float fs = std::clamp(H / 40.0f, 10.0f, 26.0f);
  const float left = fs * 3.2f, bar = fs * 6.0f, top = fs * 5.0f, bottom = fs * 3.0f;
  const float P = std::max(40.0f, std::min((W - 3 * (left + bar)) / 3, H - top - bottom));
  const float row_y = top + std::max(0.0f, (H - top - bottom - P) / 2);
  const std::vector<float>* values[3] = {&m.max_phi, &m.min_phi, &m.admissible};
  const char* names[3] = {"max \xcf\x86 over the actions", "min \xcf\x86 over the actions",
                          "admissible fraction"};
  const char* bar_names[3] = {"\xcf\x86", "\xcf\x86", ""};
  // world position => pixels of a panel
  const float span = w.hi - w.lo;
  std::vector<MapPanelBox> boxes;
  for (int p = 0; p < 3; ++p) {
    const MapPanelBox b{left + p * (left + P + bar), row_y, P};
    boxes.push_back(b);
    auto px = [&](float x) { return b.x + (x - w.lo) / span * P; };
    auto py = [&](float y) { return b.y + (w.hi - y) / span * P; };
    const std::vector<float>& v = *values[p];
    float lo = p == 2 ? 0.0f : *std::min_element(v.begin(), v.end());
    float hi = p == 2 ? 1.0f : *std::max_element(v.begin(), v.end());
    if (hi - lo < 1e-6f) hi = lo + 1e-6f;
    const float cw = P / m.nx, ch = P / m.ny;
    for (int r = 0; r < m.ny; ++r)
      for (int c = 0; c < m.nx; ++c)
        s.rect(b.x + c * cw, b.y + (m.ny - 1 - r) * ch, cw + 0.6f, ch + 0.6f,
               viridis((v[static_cast<size_t>(r) * m.nx + c] - lo) / (hi - lo)));
    // where the admissible set becomes empty: max phi = threshold (cell-centre grid units)
    const std::vector<float> seg = level_set(m.max_phi, m.nx, m.ny, lab.threshold);
    auto gx = [&](float i) { return b.x + (i + 0.5f) * cw; };
    auto gy = [&](float j) { return b.y + (m.ny - 0.5f - j) * ch; };
    for (size_t k = 0; k + 3 < seg.size(); k += 4)
      s.line(gx(seg[k]), gy(seg[k + 1]), gx(seg[k + 2]), gy(seg[k + 3]), 2.0f, kContour);
    for (const Rect& r : w.rects) {
      s.rect_outline(px(r.cx - r.hx), py(r.cy + r.hy), 2 * r.hx / span * P, 2 * r.hy / span * P,
                     3.0f, kWhite);
      s.rect_outline(px(r.cx - r.hx), py(r.cy + r.hy), 2 * r.hx / span * P, 2 * r.hy / span * P,
                     1.2f, kBlack);
    }
    if (traj) {
      std::vector<float> xy;
      for (int t = 0; t <= traj->steps; ++t) {
        xy.push_back(px(traj->state(t)[0]));
        xy.push_back(py(traj->state(t)[1]));
      }
      s.polyline(xy.data(), traj->steps + 1, 4.5f, kWhite);
      s.polyline(xy.data(), traj->steps + 1, 2.5f, kPath);
      s.disc(xy[0], xy[1], fs * 0.35f, kWhite);
      const float gr = w.goal_dist / span * P;
      s.ring(px(traj->goal[0]), py(traj->goal[1]), gr - 1.5f, gr + 1.5f, kWhite);
    }
    s.rect_outline(b.x, b.y, P, P, 1.0f, kAxis);
    const std::vector<double> ticks = nice_ticks(w.lo, w.hi, 5);
    const double ts = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
    for (double t : ticks) {
      const float tx = px(static_cast<float>(t)), ty = py(static_cast<float>(t));
      s.line(tx, b.y + P, tx, b.y + P + fs * 0.3f, 1.0f, kAxis);
      s.text(tx, b.y + P + fs * 0.45f, tick_label(t, ts), fs * 0.8f, kBlack, HAlign::kCenter,
             VAlign::kTop);
      s.line(b.x - fs * 0.3f, ty, b.x, ty, 1.0f, kAxis);
      s.text(b.x - fs * 0.45f, ty, tick_label(t, ts), fs * 0.8f, kBlack, HAlign::kRight,
             VAlign::kMiddle);
    }
    s.text(b.x + P / 2, b.y + P + fs * 1.7f, w.state_names[0], fs * 0.9f, kBlack, HAlign::kCenter,
           VAlign::kTop);
    s.text(b.x - fs * 2.2f, b.y + P / 2, w.state_names[1], fs * 0.9f, kBlack, HAlign::kCenter,
           VAlign::kMiddle, true);
    s.text(b.x + P / 2, b.y - fs * 0.5f, names[p], fs * 0.95f, kBlack, HAlign::kCenter,
           VAlign::kBottom);
    const float* mark =
        p < 2 && lab.threshold >= lo && lab.threshold <= hi ? &lab.threshold : nullptr;
    colour_bar(s, b.x + P + fs * 0.8f, b.y + fs * 0.8f, b.y + P, fs * 1.0f, lo, hi, fs,
               bar_names[p], mark);
  }
  s.text(W / 2, fs * 0.6f, lab.title, fs * 1.2f, kBlack, HAlign::kCenter, VAlign::kTop);
  s.text(W / 2, fs * 2.2f, lab.subtitle, fs * 0.85f, kAxis, HAlign::kCenter, VAlign::kTop);
  return boxes;
}

}  // namespace camx::render
