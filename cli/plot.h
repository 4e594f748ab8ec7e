// `camx plot`: a sweep's safety rate and reward versus agents (or obstacles, map size,
// density), one line per method and model, error bars of one standard deviation.
#pragma once

#include <optional>
#include <string>

namespace camx::cli {

struct PlotArgs {
  std::string dir;                 // a sweep's output directory (its summary.csv)
  std::optional<std::string> out;  // PNG, default DIR/figure.png
  std::optional<std::string> x;    // agents, obstacles, size or density (default: what varies)
  int width = 1600, height = 640;
};

int run_plot(const PlotArgs& args);

}  // namespace camx::cli
