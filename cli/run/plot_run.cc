#include "cli/run/plot_run.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "cli/run/output.h"
#include "core/io/input_file.h"
#include "render/plot.h"

namespace camx::run {

namespace {

namespace fs = std::filesystem;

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

Result<Table> read_table(const fs::path& csv, std::initializer_list<const char*> need) {
  auto t = read_csv_table(csv.string());
  if (!t) return t.error();
  for (const char* n : need)
    if (!t->col.count(n)) return Error{csv.string() + ":1: column '" + n + "' is missing"};
  if (t->rows.empty()) return Error{csv.string() + " has no rows yet"};
  return t;
}

Status write_figure(const render::Figure& fig, const PlotRequest& a, const std::string& out) {
  return write_figure_png(fig, a.width, a.height, out);
}

// a training run's curves (train_log.csv of any trainer): loss, unsafe rate and success rate
// versus episodes, of the training episodes and of the validations
RunStatus plot_training(const PlotRequest& a, std::string& report) {
  const fs::path csv = fs::path(a.dir) / "train_log.csv";
  auto t = read_table(csv, {"episode", "loss", "unsafe_rate", "success_rate", "val_unsafe_rate",
                            "val_success_rate"});
  if (!t) return bad_input(t.error().message);
  struct Curve {
    const char* ylabel;
    const char* train;
    const char* val;
  };
  const Curve curves[] = {{"loss", "loss", nullptr},
                          {"unsafe rate", "unsafe_rate", "val_unsafe_rate"},
                          {"success rate", "success_rate", "val_success_rate"}};
  render::Figure fig;
  fig.title = a.dir + ": training episodes (each logged round) and validations";
  int validations = 0;
  for (const Curve& c : curves) {
    render::Panel p;
    p.xlabel = "episodes";
    p.ylabel = c.ylabel;
    render::Series tr{"training episodes", {}, {}, {}}, va{"validation", {}, {}, {}};
    for (const auto& r : t->rows) {
      try {
        const double x = std::stod(r[t->col["episode"]]);
        tr.x.push_back(x);
        tr.y.push_back(std::stod(r[t->col[c.train]]));
        tr.err.push_back(0);
        if (c.val && !r[t->col[c.val]].empty()) {
          va.x.push_back(x);
          va.y.push_back(std::stod(r[t->col[c.val]]));
          va.err.push_back(0);
        }
      } catch (const std::exception&) {
        return bad_input(csv.string() + ": a row holds a field that is not a number");
      }
    }
    validations = std::max(validations, static_cast<int>(va.x.size()));
    p.series.push_back(tr);
    if (c.val) p.series.push_back(va);
    fig.panels.push_back(p);
  }
  const std::string out = a.out.value_or((fs::path(a.dir) / "training.png").string());
  if (Status st = write_figure(fig, a, out); !st) return failed(st.error().message);
  report = "wrote " + out + " (" + std::to_string(t->rows.size()) + " rounds, " +
           std::to_string(validations) + " validations)\n";
  return {};
}

}  // namespace

namespace {

// the x axis: the one asked for, else the first that varies (the rows of summary.csv)
Result<const Axis*> plot_x_axis(const PlotRequest& a,
                                const std::vector<std::vector<std::string>>& rows,
                                std::map<std::string, size_t>& col) {
  const Axis* x = nullptr;
  auto varies = [&](const Axis& ax) {
    std::set<std::string> v;
    for (const auto& r : rows) v.insert(r[col[ax.column]]);
    return v.size() > 1;
  };
  if (a.x) {
    for (const Axis& ax : kAxes)
      if (*a.x == ax.key) x = &ax;
    if (!x) return Error{"--x-axis must be agents, obstacles, size or density, got '" + *a.x + "'"};
  } else {
    for (const Axis& ax : kAxes)
      if (!x && varies(ax)) x = &ax;
    if (!x) x = &kAxes[0];
  }
  return x;
}

// the axes that vary independently of x, once (labels name them); one that x determines (the
// dynamic setting's map size grows with the agents) is part of the x axis
std::set<const Axis*> varying_axes(const Axis* x, const std::vector<std::vector<std::string>>& rows,
                                   std::map<std::string, size_t>& col) {
  auto varies = [&](const Axis& ax) {
    std::set<std::string> v;
    for (const auto& r : rows) v.insert(r[col[ax.column]]);
    return v.size() > 1;
  };
  auto follows_x = [&](const Axis& ax) {
    std::map<std::string, std::set<std::string>> at;
    for (const auto& r : rows) at[r[col[x->column]]].insert(r[col[ax.column]]);
    for (const auto& [xv, values] : at)
      if (values.size() > 1) return false;
    return true;
  };
  std::set<const Axis*> varying;
  for (const Axis& ax : kAxes)
    if (&ax != x && varies(ax) && !follows_x(ax)) varying.insert(&ax);
  return varying;
}

// a series' points in x order
void sort_series(render::Series& s) {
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
}

}  // namespace

Status write_figure_png(const render::Figure& fig, int width, int height, const std::string& out) {
  auto ren = render::Renderer::create(width, height, 4);
  if (!ren) return ren.error();
  render::Scene scene(width, height);
  render::plot_scene(fig, **ren, scene);
  render::Image img;
  (*ren)->render(scene, img);
  return render::write_png(img, out);
}

RunStatus run_plot(const PlotRequest& a, std::string& report) {
  if (Status st = render::check_figure_size(a.width, a.height); !st)
    return bad_input(st.error().message);
  const fs::path csv = fs::path(a.dir) / "summary.csv";
  if (!path_exists(csv) && path_exists((fs::path(a.dir) / "train_log.csv").string()))
    return plot_training(a, report);
  if (!path_exists(csv))
    return bad_input("cannot read " + csv.string() +
                     " (a directory written by `camx sweep` or `camx train` was expected)");
  auto table = read_table(
      csv, {"method", "model", "agents", "min_obstacles", "size", "density", "safety_rate_mean",
            "safety_rate_std", "reward_mean", "reward_std", "episodes"});
  if (!table) return bad_input(table.error().message + " (run the sweep first)");
  std::map<std::string, size_t>& col = table->col;
  const std::vector<std::vector<std::string>>& rows = table->rows;

  auto x_or = plot_x_axis(a, rows, col);
  if (!x_or) return bad_input(x_or.error().message);
  const Axis* x = *x_or;
  const std::set<const Axis*> varying = varying_axes(x, rows, col);
  // the models each method ran with
  std::map<std::string, std::set<std::string>> models;
  for (const auto& r : rows)
    if (!r[col["model"]].empty()) models[r[col["method"]]].insert(r[col["model"]]);

  // series: method (and model when that method ran with several), plus the other axes that vary
  std::map<std::string, std::pair<render::Series, render::Series>> series;
  std::vector<std::string> order;
  for (const auto& r : rows) {
    std::string label = r[col["method"]];
    if (models[label].size() > 1) label += " (" + r[col["model"]] + ")";
    for (const Axis& ax : kAxes)
      if (varying.count(&ax)) label += ", " + std::string(ax.key) + " " + r[col[ax.column]];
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
    sort_series(series[l].first);
    sort_series(series[l].second);
    ps.series.push_back(series[l].first);
    pr.series.push_back(series[l].second);
  }
  fig.panels = {ps, pr};

  const std::string out = a.out.value_or((fs::path(a.dir) / "figure.png").string());
  if (Status st = write_figure(fig, a, out); !st) return failed(st.error().message);
  report = "wrote " + out + " (" + std::to_string(order.size()) + " series, x = " + x->key + "):";
  for (size_t i = 0; i < order.size(); ++i) report += (i ? ", " : " ") + order[i];
  report += "\n";
  return {};
}

}  // namespace camx::run
