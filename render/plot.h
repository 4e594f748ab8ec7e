// Line plots with error bars (the paper's overall-performance figure): panels side by side,
// one line per series, a shared legend.
#pragma once

#include <string>
#include <vector>

#include "render/renderer.h"

namespace camx::render {

struct Series {
  std::string label;
  std::vector<double> x, y, err;  // (n) each; err is the half-height of the error bar
};

struct Panel {
  std::string xlabel, ylabel;
  std::vector<Series> series;
  bool log_x = false;  // log2 axis (agent counts)
};

struct Figure {
  std::string title;
  std::vector<Panel> panels;
};

// "nice" tick values covering [lo, hi]: about `target` multiples of 1, 2 or 5 x 10^k
std::vector<double> nice_ticks(double lo, double hi, int target = 5);
// a tick label with as many decimals as the step needs
std::string tick_label(double v, double step);

// the categorical colour of series i
Rgba series_color(int i);

// The figure's scene; the renderer measures text for the layout.
void plot_scene(const Figure& figure, Renderer& renderer, Scene& out);

// a figure's size (plots, landscapes, maps): [200, 8192] x [150, 8192] pixels, else the message
// naming the flags
Status check_figure_size(int width, int height);

}  // namespace camx::render
