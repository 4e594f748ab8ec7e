#include "render/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>

namespace camx::render {

namespace {

const Rgba kBlack{0, 0, 0, 1}, kGrid{0.88f, 0.88f, 0.88f, 1}, kAxis{0.2f, 0.2f, 0.2f, 1};

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) {
    const double pad = std::max(1e-9, std::abs(lo) * 0.01);
    lo -= pad;
    hi += pad;
  }
  // the step of 1, 2 or 5 x 10^k whose tick count inside [lo, hi] is nearest the target
  auto ticks = [&](double step) {
    std::vector<double> t;
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
      t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
    return t;
  };
  const double mag = std::pow(10.0, std::floor(std::log10((hi - lo) / std::max(1, target))));
  std::vector<double> best;
  for (double m : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0}) {
    std::vector<double> t = ticks(m * mag);
    if (t.size() >= 2 && (best.empty() || std::abs(static_cast<int>(t.size()) - target) <
                                              std::abs(static_cast<int>(best.size()) - target)))
      best = std::move(t);
  }
  return best.empty() ? std::vector<double>{lo, hi} : best;
}

std::string tick_label(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 8);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

Rgba series_color(int i) {
  // a colour-blind-friendly categorical palette (Okabe-Ito), then hues
  static constexpr float kPalette[8][3] = {
      {0.00f, 0.45f, 0.70f}, {0.90f, 0.62f, 0.00f}, {0.00f, 0.62f, 0.45f}, {0.80f, 0.47f, 0.65f},
      {0.34f, 0.71f, 0.91f}, {0.84f, 0.37f, 0.00f}, {0.94f, 0.89f, 0.26f}, {0.30f, 0.30f, 0.30f}};
  if (i < 8) return {kPalette[i][0], kPalette[i][1], kPalette[i][2], 1};
  return hue_color(static_cast<float>(i) * 0.618034f, 0.7f, 0.75f);
}

namespace {

// a panel's series: error bars, lines, markers, each in the colour of its name
void draw_series(const Panel& p, const std::vector<std::string>& names,
                 const std::function<float(double)>& px, const std::function<float(double)>& py,
                 float fs, Scene& s) {
  const float lw = std::max(2.0f, fs * 0.14f);
  for (const Series& q : p.series) {
    const int ci = static_cast<int>(std::find(names.begin(), names.end(), q.label) - names.begin());
    const Rgba c = series_color(ci);
    std::vector<float> pts;
    for (size_t k = 0; k < q.x.size(); ++k) {
      if (!std::isfinite(q.y[k])) continue;
      const float X = px(q.x[k]), Y = py(q.y[k]);
      const double e = k < q.err.size() && std::isfinite(q.err[k]) ? q.err[k] : 0.0;
      if (e > 0) {
        const float ya = py(q.y[k] - e), yb = py(q.y[k] + e), cap = fs * 0.3f;
        s.line(X, ya, X, yb, lw * 0.6f, c);
        s.line(X - cap, ya, X + cap, ya, lw * 0.6f, c);
        s.line(X - cap, yb, X + cap, yb, lw * 0.6f, c);
      }
      pts.push_back(X);
      pts.push_back(Y);
    }
    s.polyline(pts.data(), static_cast<int>(pts.size() / 2), lw, c);
    for (size_t k = 0; k + 1 < pts.size(); k += 2) s.disc(pts[k], pts[k + 1], lw * 1.6f, c);
  }
}

// panel pi of the figure's np, below `top`: its ranges, grid, axes, ticks, labels and series
void draw_panel(const Panel& p, int pi, float pw, float top, const std::vector<std::string>& names,
                Renderer& ren, float H, float fs, Scene& s) {
  // data ranges
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  std::set<double> xs;
  for (const Series& q : p.series)
    for (size_t k = 0; k < q.x.size(); ++k) {
      const double e = k < q.err.size() && std::isfinite(q.err[k]) ? q.err[k] : 0.0;
      if (!std::isfinite(q.y[k])) continue;
      x0 = std::min(x0, q.x[k]);
      x1 = std::max(x1, q.x[k]);
      y0 = std::min(y0, q.y[k] - e);
      y1 = std::max(y1, q.y[k] + e);
      xs.insert(q.x[k]);
    }
  if (xs.empty()) {
    x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  }
  const bool logx = p.log_x && x0 > 0;
  auto tx = [&](double v) { return logx ? std::log2(v) : v; };
  double a0 = tx(x0), a1 = tx(x1);
  if (!(a1 > a0)) {
    a0 -= 0.5;
    a1 += 0.5;
  }
  const double apad = (a1 - a0) * 0.06;
  a0 -= apad;
  a1 += apad;
  if (y1 > y0) {
    // a margin so that markers and error bars stay clear of the frame
    const double pad = (y1 - y0) * 0.04;
    y0 -= pad;
    y1 += pad;
  }
  std::vector<double> yt = nice_ticks(y0, y1, 5);
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  const double b0 = std::min(yt.front(), y0), b1 = std::max(yt.back(), y1);

  float label_w = 0;
  for (double v : yt) label_w = std::max(label_w, ren.text_width(tick_label(v, ystep), fs * 0.85f));
  const float left = static_cast<float>(pi) * pw + fs * 2.2f + label_w + fs * 0.6f;
  const float right = static_cast<float>(pi + 1) * pw - fs * 1.2f;
  const float bottom = H - fs * 3.4f;
  const float ptop = top + fs * 0.5f;
  auto px = [&](double v) {
    return left + static_cast<float>((tx(v) - a0) / (a1 - a0)) * (right - left);
  };
  auto py = [&](double v) {
    return bottom - static_cast<float>((v - b0) / (b1 - b0)) * (bottom - ptop);
  };

  // grid, axes, ticks
  for (double v : yt) {
    s.line(left, py(v), right, py(v), 1.0f, kGrid);
    s.text(left - fs * 0.4f, py(v), tick_label(v, ystep), fs * 0.85f, kBlack, HAlign::kRight,
           VAlign::kMiddle);
  }
  std::vector<double> xt(xs.begin(), xs.end());
  if (!logx && xt.size() > 12) xt = nice_ticks(x0, x1, 6);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  for (double v : xt) {
    s.line(px(v), bottom, px(v), bottom + fs * 0.3f, 1.0f, kAxis);
    const bool integral = std::abs(v - std::round(v)) < 1e-9;
    s.text(px(v), bottom + fs * 0.5f, integral ? tick_label(v, 1.0) : tick_label(v, xstep),
           fs * 0.85f, kBlack, HAlign::kCenter, VAlign::kTop);
  }
  s.rect_outline(left, ptop, right - left, bottom - ptop, 1.0f, kAxis);
  s.text((left + right) / 2, H - fs * 0.6f, p.xlabel + (logx ? " (log scale)" : ""), fs, kBlack,
         HAlign::kCenter, VAlign::kBottom);
  s.text(static_cast<float>(pi) * pw + fs * 0.4f, (ptop + bottom) / 2, p.ylabel, fs, kBlack,
         HAlign::kCenter, VAlign::kTop, true);

  draw_series(p, names, px, py, fs, s);
}

}  // namespace

void plot_scene(const Figure& fig, Renderer& ren, Scene& s) {
  s = Scene(ren.width(), ren.height());
  const float W = static_cast<float>(ren.width()), H = static_cast<float>(ren.height());
  const float fs = std::clamp(H / 36.0f, 11.0f, 28.0f);  // base font size

  // title and legend (one row of all series names, from the first panel that has them)
  float top = fs * 0.6f;
  if (!fig.title.empty()) {
    s.text(W / 2, top, fig.title, fs * 1.25f, kBlack, HAlign::kCenter, VAlign::kTop);
    top += fs * 2.0f;
  }
  std::vector<std::string> names;
  for (const Panel& p : fig.panels)
    for (const Series& q : p.series)
      if (std::find(names.begin(), names.end(), q.label) == names.end()) names.push_back(q.label);
  float legend_w = 0;
  for (const std::string& n : names) legend_w += fs * 2.6f + ren.text_width(n, fs) + fs * 1.2f;
  float lx = std::max(fs, (W - legend_w) / 2);
  for (size_t i = 0; i < names.size(); ++i) {
    const Rgba c = series_color(static_cast<int>(i));
    s.line(lx, top + fs * 0.5f, lx + fs * 2.0f, top + fs * 0.5f, std::max(2.0f, fs * 0.15f), c);
    s.disc(lx + fs, top + fs * 0.5f, fs * 0.28f, c);
    s.text(lx + fs * 2.6f, top + fs * 0.5f, names[i], fs, kBlack, HAlign::kLeft, VAlign::kMiddle);
    lx += fs * 2.6f + ren.text_width(names[i], fs) + fs * 1.2f;
  }
  top += fs * 2.0f;

  const int np = std::max<int>(1, static_cast<int>(fig.panels.size()));
  const float pw = W / static_cast<float>(np);
  for (int pi = 0; pi < static_cast<int>(fig.panels.size()); ++pi)
    draw_panel(fig.panels[pi], pi, pw, top, names, ren, H, fs, s);
}

Status check_figure_size(int width, int height) {
  if (width < 200 || height < 150 || width > 8192 || height > 8192)
    return Error{"--width/--height must be in [200, 8192] x [150, 8192], got " +
                 std::to_string(width) + "x" + std::to_string(height)};
  return Ok{};
}

}  // namespace camx::render
