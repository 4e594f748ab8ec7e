#include "cli/run/plot_run.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "render/plot.h"

namespace camx::run {

namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// the grid axes a sweep can vary: summary.csv column, axis label, log scale
struct Axis {
  const char* key;
  const char* column;
  const char* label;
  bool log;
};
constexpr Axis kAxes[] = {{"agents", "agents", "agents", true},
                          {"obstacles", "min_obstacles", "obstacles", false},
                          {"size", "size", "map size", false},
                          {"density", "density", "obstacle density", false}};

}  // namespace

RunStatus run_plot(const PlotRequest& a, std::string& report) {
  const fs::path csv = fs::path(a.dir) / "summary.csv";
  std::ifstream in(csv);
  if (!in)
    return bad_input("cannot read " + csv.string() +
                     " (a directory written by `camx sweep` was expected)");
  if (Status st = render::check_figure_size(a.width, a.height); !st)
    return bad_input(st.error().message);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* need :
       {"method", "model", "agents", "min_obstacles", "size", "density", "safety_rate_mean",
        "safety_rate_std", "reward_mean", "reward_std", "episodes"})
    if (!col.count(need)) return bad_input(csv.string() + ":1: column '" + need + "' is missing");
  std::vector<std::vector<std::string>> rows;
  for (int ln = 2; std::getline(in, line); ++ln) {
    if (line.empty()) continue;
    rows.push_back(split(line));
    if (rows.back().size() != header.size())
      return bad_input(csv.string() + ":" + std::to_string(ln) + ": " +
                       std::to_string(rows.back().size()) + " fields, the header has " +
                       std::to_string(header.size()));
  }
  if (rows.empty()) return bad_input(csv.string() + " has no rows yet (run the sweep first)");

  // the x axis: the one asked for, else the first that varies
  const Axis* x = nullptr;
  auto varies = [&](const Axis& ax) {
    std::set<std::string> v;
    for (const auto& r : rows) v.insert(r[col[ax.column]]);
    return v.size() > 1;
  };
  if (a.x) {
    for (const Axis& ax : kAxes)
      if (*a.x == ax.key) x = &ax;
    if (!x)
      return bad_input("--x-axis must be agents, obstacles, size or density, got '" + *a.x + "'");
  } else {
    for (const Axis& ax : kAxes)
      if (!x && varies(ax)) x = &ax;
    if (!x) x = &kAxes[0];
  }
  // the axes that vary, once (labels name them)
  std::set<const Axis*> varying;
  for (const Axis& ax : kAxes)
    if (varies(ax)) varying.insert(&ax);
  std::set<std::string> models;
  for (const auto& r : rows)
    if (!r[col["model"]].empty()) models.insert(r[col["model"]]);

  // series: method (and model when several), plus the other axes that vary
  std::map<std::string, std::pair<render::Series, render::Series>> series;
  std::vector<std::string> order;
  for (const auto& r : rows) {
    std::string label = r[col["method"]];
    if (models.size() > 1 && !r[col["model"]].empty()) label += " (" + r[col["model"]] + ")";
    for (const Axis& ax : kAxes)
      if (&ax != x && varying.count(&ax))
        label += ", " + std::string(ax.key) + " " + r[col[ax.column]];
    if (!series.count(label)) order.push_back(label);
    auto& [safety, reward] = series[label];
    safety.label = reward.label = label;
    try {
      const double xv = std::stod(r[col[x->column]]);
      safety.x.push_back(xv);
      reward.x.push_back(xv);
      safety.y.push_back(std::stod(r[col["safety_rate_mean"]]));
      safety.err.push_back(std::stod(r[col["safety_rate_std"]]));
      reward.y.push_back(std::stod(r[col["reward_mean"]]));
      reward.err.push_back(std::stod(r[col["reward_std"]]));
    } catch (const std::exception&) {
      return bad_input(csv.string() + ": a row of '" + label +
                       "' holds a field that is not a number");
    }
  }
  render::Figure fig;
  int episodes = 0;
  for (const auto& r : rows) episodes = std::max(episodes, std::atoi(r[col["episodes"]].c_str()));
  fig.title = rows[0][col["env"]] + ", " + rows[0][col["setting"]] + " setting: mean over up to " +
              std::to_string(episodes) + " episodes per point, error bars one standard deviation";
  render::Panel ps, pr;
  ps.xlabel = pr.xlabel = x->label;
  ps.log_x = pr.log_x = x->log;
  ps.ylabel = "safety rate";
  pr.ylabel = "reward";
  for (const std::string& l : order) {
    // points in x order
    auto sort_series = [](render::Series& s) {
      std::vector<size_t> idx(s.x.size());
      for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
      std::sort(idx.begin(), idx.end(), [&](size_t i, size_t j) { return s.x[i] < s.x[j]; });
      render::Series t{s.label, {}, {}, {}};
      for (size_t i : idx) {
        t.x.push_back(s.x[i]);
        t.y.push_back(s.y[i]);
        t.err.push_back(s.err[i]);
      }
      s = t;
    };
    sort_series(series[l].first);
    sort_series(series[l].second);
    ps.series.push_back(series[l].first);
    pr.series.push_back(series[l].second);
  }
  fig.panels = {ps, pr};

  auto ren = render::Renderer::create(a.width, a.height, 4);
  if (!ren) return bad_input(ren.error().message);
  render::Scene scene(a.width, a.height);
  render::plot_scene(fig, **ren, scene);
  render::Image img;
  (*ren)->render(scene, img);
  const std::string out = a.out.value_or((fs::path(a.dir) / "figure.png").string());
  if (Status st = render::write_png(img, out); !st) return failed(st.error().message);
  char text[512];
  std::snprintf(text, sizeof text, "wrote %s (%zu series, x = %s)\n", out.c_str(), order.size(),
                x->key);
  report = text;
  return {};
}

}  // namespace camx::run
