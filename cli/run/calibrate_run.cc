#include "cli/run/calibrate_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "cli/run/output.h"
#include "cli/run/plot_run.h"
#include "cli/run/sweep_run.h"
#include "core/engine/task.h"
#include "core/io/dir_lock.h"
#include "core/io/output_file.h"
#include "core/io/safetensors.h"
#include "core/io/yaml_keys.h"
#include "core/nn/cam_model.h"
#include "core/train/param_io.h"
#include "envs/registry.h"
#include "render/plot.h"

namespace camx::run {

namespace fs = std::filesystem;

namespace {

// the shortest decimal that reads back as v ("0.07", not exact_text's "0.070000000000000007")
std::string number(double v) {
  char buf[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string default_label(const SuiteEntry& e) {
  std::string l = e.setting + "-" + std::to_string(e.agents);
  if (e.obstacles >= 0) l += "-obstacles" + std::to_string(e.obstacles);
  if (e.density) l += "-density" + number(*e.density);
  return l;
}

std::string suite_text(const Suite& s) {
  std::string t;
  for (const SuiteEntry& e : s.entries)
    t += (t.empty() ? "" : "; ") + e.label + " x " +
         std::to_string(e.cases > 0 ? e.cases : s.cases);
  return t + " (case seeds from " + std::to_string(s.seed) + ")";
}

Status check_suite(const Suite& s, const std::string& where) {
  if (s.seed < kCalibrationSeeds)
    return Error{where + "case seeds from " + std::to_string(s.seed) +
                 " overlap the shipped tables and figures' (they use case seeds below " +
                 std::to_string(kCalibrationSeeds) + "); a calibration's start at " +
                 std::to_string(kCalibrationSeeds) + " or above"};
  if (s.entries.empty()) return Error{where + "the suite has no settings"};
  if (s.thresholds.empty()) return Error{where + "no thresholds to try"};
  for (double t : s.thresholds)
    if (!std::isfinite(t) || t < -1 || t > 1)
      return Error{where + "a threshold must be a number in [-1, 1], got " + number(t)};
  return Ok{};
}

// one settings entry of a suite file
Status read_entry(const std::string& path, const YAML::Node& node, const EnvSpec& spec,
                  SuiteEntry& e) {
  if (!node.IsMap())
    return Error{where(path, node.Mark()) + ": a setting is a mapping {setting, agents, ...}"};
  if (auto st = check_unique_keys(path, node); !st) return st;
  const std::vector<std::string> keys = {"setting", "agents", "obstacles",
                                         "density", "cases",  "label"};
  if (auto st = read_each_key(path, node, keys,
                              [&](const std::string& k, const YAML::Node& v, Status& st) {
                                if (k == "setting") st = read_scalar(path, v, k, e.setting);
                                else if (k == "agents") st = read_scalar(path, v, k, e.agents);
                                else if (k == "obstacles") st = read_scalar(path, v, k, e.obstacles);
                                else if (k == "cases") st = read_scalar(path, v, k, e.cases);
                                else if (k == "label") st = read_scalar(path, v, k, e.label);
                                else if (k == "density") {
                                  double d = 0;
                                  st = read_scalar(path, v, k, d);
                                  e.density = d;
                                } else return false;
                                return true;
                              });
      !st)
    return st;
  const std::string at = where(path, node.Mark()) + ": ";
  if (std::find(spec.settings.begin(), spec.settings.end(), e.setting) == spec.settings.end())
    return Error{at + "key 'setting': the " + spec.name + " env has no setting '" + e.setting +
                 "'"};
  if (e.agents < 1) return Error{at + "key 'agents': expected at least 1"};
  if (e.cases < 0) return Error{at + "key 'cases': expected a positive count"};
  if (e.label.empty()) e.label = default_label(e);
  return Ok{};
}

}  // namespace

Suite default_suite(const EnvSpec& spec) {
  Suite s;
  s.thresholds = {0.0, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1};
  for (const SettingPoint& p : spec.calibration_points) {
    SuiteEntry e{"", p.setting, p.agents, p.obstacles, p.density, 0};
    e.label = default_label(e);
    s.entries.push_back(e);
  }
  s.text = suite_text(s);
  return s;
}

Result<Suite> read_suite(const std::string& path, const EnvSpec& spec) {
  auto root = load_key_mapping(path, "calibration suite");
  if (!root) return root.error();
  Suite s;
  s.thresholds.clear();
  const std::vector<std::string> keys = {"seed",      "cases",      "thresholds",
                                         "max_steps", "candidates", "settings"};
  Status st = read_each_key(path, *root, keys, [&](const std::string& k, const YAML::Node& v,
                                                   Status& out) {
    if (k == "seed") out = read_scalar(path, v, k, s.seed);
    else if (k == "cases") out = read_scalar(path, v, k, s.cases);
    else if (k == "max_steps") out = read_scalar(path, v, k, s.max_steps);
    else if (k == "candidates") out = read_scalar(path, v, k, s.candidates);
    else if (k == "thresholds" || k == "settings") {
      if (!v.IsSequence()) {
        out = Error{where(path, v.Mark()) + ": key '" + k + "': expected a list"};
        return true;
      }
      for (const YAML::Node& item : v) {
        if (k == "thresholds") {
          double t = 0;
          if (out = read_scalar(path, item, k, t); !out) return true;
          s.thresholds.push_back(t);
        } else {
          SuiteEntry e;
          if (out = read_entry(path, item, spec, e); !out) return true;
          s.entries.push_back(e);
        }
      }
    } else {
      return false;
    }
    return true;
  });
  if (!st) return st.error();
  if (s.thresholds.empty()) s.thresholds = default_suite(spec).thresholds;
  if (s.cases < 1) return Error{path + ": key 'cases': expected at least 1"};
  if (auto c = check_suite(s, path + ": "); !c) return c.error();
  s.text = suite_text(s);
  return s;
}

int choose_threshold(const std::vector<double>& thresholds,
                     const std::vector<CalibrationRow>& rows) {
  int best = -1;
  double best_sum = 0, best_safety = 0;
  for (size_t i = 0; i < thresholds.size(); ++i) {
    double sum = 0, least = std::numeric_limits<double>::infinity();
    for (const CalibrationRow& r : rows)
      if (r.threshold == thresholds[i]) {
        sum += r.reward;
        least = std::min(least, r.safety);
      }
    const double tol = 1e-9 * std::max(1.0, std::abs(best_sum));
    const bool better = best < 0 || sum > best_sum + tol ||
                        (std::abs(sum - best_sum) <= tol &&
                         (least > best_safety ||
                          (least == best_safety && thresholds[i] < thresholds[best])));
    if (better) {
      best = static_cast<int>(i);
      best_sum = sum;
      best_safety = least;
    }
  }
  return best;
}

std::map<std::string, int> choose_task_thresholds(const Suite& suite,
                                                  const std::vector<CalibrationRow>& rows,
                                                  const EnvSpec& spec) {
  std::map<std::string, std::string> task_of;  // entry label -> its setting's task
  for (const SuiteEntry& e : suite.entries) task_of[e.label] = task_of_setting(e.setting).name();
  std::map<std::string, std::vector<CalibrationRow>> by_task;
  for (const CalibrationRow& r : rows) by_task[task_of.at(r.label)].push_back(r);
  std::map<std::string, int> out;
  for (const std::string& setting : spec.settings) {
    auto own = by_task.find(task_of_setting(setting).name());
    if (own != by_task.end()) out[setting] = choose_threshold(suite.thresholds, own->second);
  }
  return out;
}

namespace {

// the model entry of threshold i in an entry's sweep
std::string entry_model(int i) { return "t" + std::to_string(i); }

// an entry's sweep file: the CAM at every threshold, one grid point
// (no thread count: results do not depend on it, so a calibration resumes with any)
std::string entry_sweep(const Suite& s, const SuiteEntry& e, const EnvSpec& spec,
                        const std::string& model, const std::string& out) {
  std::ostringstream y;
  y << "# a calibration's entry " << e.label << " (camx calibrate)\n";
  y << "env: " << spec.name << "\nsetting: " << e.setting << "\nmethods: [cam]\nmodels:\n";
  for (size_t i = 0; i < s.thresholds.size(); ++i)
    y << "  " << entry_model(static_cast<int>(i)) << ": {path: '" << model
      << "', threshold: " << number(s.thresholds[i]) << "}\n";
  y << "grid:\n  agents: [" << e.agents << "]\n";
  if (e.obstacles >= 0) y << "  obstacles: [" << e.obstacles << "]\n";
  if (e.density) y << "  density: [" << number(*e.density) << "]\n";
  y << "cases: " << (e.cases > 0 ? e.cases : s.cases) << "\nseed: " << s.seed << "\n";
  if (s.max_steps > 0) y << "max_steps: " << s.max_steps << "\n";
  if (s.candidates > 0) y << "candidates: " << s.candidates << "\n";
  y << "out: '" << out << "'\n";
  return y.str();
}

// the entry's rows of each threshold from its sweep's episodes
Result<std::vector<CalibrationRow>> entry_rows(const Suite& s, const SuiteEntry& e,
                                               const Table& t, const std::string& csv) {
  for (const char* c : {"model", "safety_rate", "reward", "success_rate"})
    if (!t.col.count(c)) return Error{csv + ":1: column '" + std::string(c) + "' is missing"};
  std::vector<CalibrationRow> rows;
  for (size_t i = 0; i < s.thresholds.size(); ++i) {
    CalibrationRow r{s.thresholds[i], e.label, 0, 0, 0, 0};
    for (const auto& row : t.rows) {
      if (row[t.col.at("model")] != entry_model(static_cast<int>(i))) continue;
      ++r.episodes;
      r.safety += std::stod(row[t.col.at("safety_rate")]);
      r.reward += std::stod(row[t.col.at("reward")]);
      r.success += std::stod(row[t.col.at("success_rate")]);
    }
    if (r.episodes == 0) return Error{csv + ": no episodes of threshold " + number(r.threshold)};
    r.safety /= r.episodes;
    r.reward /= r.episodes;
    r.success /= r.episodes;
    rows.push_back(r);
  }
  return rows;
}

std::string table_csv(const std::vector<CalibrationRow>& rows) {
  std::string t = "threshold,setting,episodes,safety_rate,reward,success_rate\n";
  char line[256];
  for (const CalibrationRow& r : rows) {
    std::snprintf(line, sizeof line, "%s,%s,%d,%.6f,%.6f,%.6f\n", number(r.threshold).c_str(),
                  r.label.c_str(), r.episodes, r.safety, r.reward, r.success);
    t += line;
  }
  return t;
}

Status write_calibration_figure(const Suite& s, const std::vector<CalibrationRow>& rows,
                                const std::string& out) {
  render::Figure fig;
  fig.title = "calibration: safety rate and reward versus the threshold";
  fig.panels = {{"threshold", "safety rate", {}, false}, {"threshold", "reward", {}, false}};
  for (const SuiteEntry& e : s.entries) {
    render::Series safety{e.label, {}, {}, {}}, reward{e.label, {}, {}, {}};
    for (const CalibrationRow& r : rows)
      if (r.label == e.label) {
        safety.x.push_back(r.threshold);
        safety.y.push_back(r.safety);
        safety.err.push_back(0);
        reward.x.push_back(r.threshold);
        reward.y.push_back(r.reward);
        reward.err.push_back(0);
      }
    fig.panels[0].series.push_back(safety);
    fig.panels[1].series.push_back(reward);
  }
  return write_figure_png(fig, 1600, 640, out);
}

// the model file with the chosen threshold (and each setting's, when `per` has them) and the
// calibration's facts in its metadata; the source's own setting thresholds are dropped
Status write_calibrated_model(const std::string& model, const Suite& s, int chosen,
                              const std::map<std::string, int>& per,
                              const std::vector<CalibrationRow>& rows, const std::string& out) {
  auto f = read_safetensors(model);
  if (!f) return f.error();
  auto text = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return std::string(buf);
  };
  for (auto it = f->metadata.begin(); it != f->metadata.end();)
    it = it->first.rfind("threshold.", 0) == 0 ? f->metadata.erase(it) : std::next(it);
  f->metadata["threshold"] = text(s.thresholds[chosen]);
  for (const auto& [setting, i] : per) f->metadata["threshold." + setting] = text(s.thresholds[i]);
  if (per.empty())
    f->metadata.erase("calibration.per_task");
  else
    f->metadata["calibration.per_task"] =
        "each task's threshold by the same rule over its entries alone, for every setting of "
        "that task (threshold.<setting>); 'threshold' is the whole suite's";
  f->metadata["calibration.rule"] =
      "the highest sum over the suite of the mean reward; ties to the higher least safety rate, "
      "then to the lower threshold";
  f->metadata["calibration.suite"] = s.text;
  std::string tried;
  for (double t : s.thresholds) tried += (tried.empty() ? "" : ", ") + number(t);
  f->metadata["calibration.thresholds"] = tried;
  f->metadata["calibration.table"] = table_csv(rows);
  f->metadata["calibration.source"] = model + " (fingerprint " +
                                      file_fingerprint(model) + ")";
  return write_safetensors(out, *f);
}

// the sum of reward over the rows whose setting's threshold is chosen[setting] (else `all`)
double reward_sum(const Suite& s, int all, const std::map<std::string, int>& chosen,
                  const std::vector<CalibrationRow>& rows) {
  double sum = 0;
  for (const SuiteEntry& e : s.entries) {
    auto it = chosen.find(e.setting);
    const double t = s.thresholds[it == chosen.end() ? all : it->second];
    for (const CalibrationRow& r : rows)
      if (r.label == e.label && r.threshold == t) sum += r.reward;
  }
  return sum;
}

std::string calibration_report(const std::string& model, const Suite& s, int chosen,
                               const std::map<std::string, int>& per,
                               const std::vector<CalibrationRow>& rows, const std::string& out) {
  char total[32];
  std::snprintf(total, sizeof total, "%.3f", reward_sum(s, chosen, {}, rows));
  std::string r = "calibrated " + model + " over " + s.text + ": threshold " +
                  number(s.thresholds[chosen]) + " (highest sum of reward " + total + ")\n";
  if (!per.empty()) {
    std::map<std::string, std::pair<int, std::string>> tasks;  // task -> (index, its settings)
    for (const auto& [setting, i] : per) {
      auto& [index, settings] = tasks[task_of_setting(setting).name()];
      index = i;
      settings += (settings.empty() ? "" : ", ") + setting;
    }
    std::string list;
    for (const auto& [task, t] : tasks)
      list += (list.empty() ? "" : "; ") + task + " " + number(s.thresholds[t.first]) + " (" +
              t.second + ")";
    std::snprintf(total, sizeof total, "%.3f", reward_sum(s, chosen, per, rows));
    r += "per task: " + list + " (sum of reward " + total + ")\n";
  }
  return r + "wrote " + out + "/calibration.csv, calibration.png and model.safetensors\n";
}

}  // namespace

RunStatus run_calibration(const CalibrateRequest& a, const RunHooks& hooks, std::string& report) {
  auto model = load_cam_model(a.model);
  if (!model) return bad_input(model.error().message);
  const Env* env = find_env(model->env);
  if (!env) return bad_input(a.model + ": metadata 'env' names no env camx has: " + model->env);
  const EnvSpec& spec = env->spec();
  Suite s = default_suite(spec);
  if (a.suite) {
    auto read = read_suite(*a.suite, spec);
    if (!read) return bad_input(read.error().message);
    s = std::move(*read);
  }
  if (a.thresholds) s.thresholds = *a.thresholds;
  if (auto st = check_suite(s, a.suite ? *a.suite + ": " : std::string("--thresholds: ")); !st)
    return bad_input(st.error().message);
  const std::string out =
      a.out ? *a.out : "runs/calibrate-" + fs::path(a.model).stem().string();
  auto lock = DirLock::acquire(out, "camx calibrate");
  if (!lock) return bad_input(lock.error().message);
  const std::string model_path = fs::weakly_canonical(a.model).string();
  std::vector<CalibrationRow> rows;
  for (const SuiteEntry& e : s.entries) {
    const std::string dir = fs::weakly_canonical(fs::path(out) / e.label).string();
    std::error_code ec;
    fs::create_directories(dir, ec);
    const std::string file = dir + "/sweep.yaml";
    if (auto st = write_file_atomic(file, entry_sweep(s, e, spec, model_path, dir)); !st)
      return failed(st.error().message);
    if (hooks.note) hooks.note(e.label + ": " + std::to_string(s.thresholds.size()) +
                               " thresholds (" + file + ")");
    SweepRequest r;
    r.file = file;
    r.threads = a.threads;
    if (hooks.progress) {  // each entry's counters from zero (a stop request stays)
      hooks.progress->cases_done = 0;
      hooks.progress->agent_steps = 0;
    }
    std::string sweep_report;
    Table episodes;
    if (RunStatus st = run_sweep(r, hooks, sweep_report, &episodes); !st.ok()) return st;
    auto got = entry_rows(s, e, episodes, dir + "/episodes.csv");
    if (!got) return failed(got.error().message);
    rows.insert(rows.end(), got->begin(), got->end());
  }
  const int chosen = choose_threshold(s.thresholds, rows);
  const std::map<std::string, int> per =
      a.per_task ? choose_task_thresholds(s, rows, spec) : std::map<std::string, int>{};
  if (auto st = write_file_atomic(out + "/calibration.csv", table_csv(rows)); !st)
    return failed(st.error().message);
  if (auto st = write_calibration_figure(s, rows, out + "/calibration.png"); !st)
    return failed(st.error().message);
  if (auto st = write_calibrated_model(a.model, s, chosen, per, rows, out + "/model.safetensors");
      !st)
    return failed(st.error().message);
  report = calibration_report(a.model, s, chosen, per, rows, out);
  return {};
}

}  // namespace camx::run
