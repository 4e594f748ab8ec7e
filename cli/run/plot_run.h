// `camx plot` as a library call: the paper's overall-performance figure of a sweep directory,
// safety rate and reward versus agents (or obstacles, map size, density), one line per method
// and model, error bars of one standard deviation.
#pragma once

#include <optional>
#include <string>

#include "cli/run/hooks.h"

namespace camx::run {

struct PlotRequest {
  std::string dir;                 // a sweep's output directory (its summary.csv)
  std::optional<std::string> out;  // PNG, default DIR/figure.png
  std::optional<std::string> x;    // agents, obstacles, size or density (default: what varies)
  int width = 1600, height = 640;
};

RunStatus run_plot(const PlotRequest& request, std::string& report);

}  // namespace camx::run

namespace camx::render {
struct Figure;
}

namespace camx::run {

// a figure drawn off-screen to a PNG file (written atomically)
Status write_figure_png(const render::Figure& figure, int width, int height,
                        const std::string& out);

}  // namespace camx::run
