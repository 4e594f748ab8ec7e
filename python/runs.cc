// The `camx` Python module: evaluate and sweep (their episodes as numpy columns), read_table.
#include "python/common.h"

namespace camx::python {

namespace {

// ---- tables as columns (sweeps, single-agent worlds, read_table) ----

// a camx table's columns as numpy arrays: a column of numbers becomes int64 (every cell an
// integer) or float64, else str
py::dict table_columns(const run::Table& t) {
  const std::vector<std::string>& names = t.header;
  std::vector<std::vector<std::string>> cols(names.size());
  for (const auto& row : t.rows)
    for (size_t c = 0; c < row.size(); ++c) cols[c].push_back(row[c]);
  py::module_ np = py::module_::import("numpy");
  py::dict out;
  for (size_t c = 0; c < names.size(); ++c) {
    // a column of numbers becomes int64 (every cell an integer) or float64, else str
    bool ints = true, nums = true;
    for (const std::string& v : cols[c]) {
      char* end = nullptr;
      std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0') nums = ints = false;
      if (v.find_first_of(".eEn") != std::string::npos) ints = false;
    }
    py::list values;
    for (const std::string& v : cols[c]) {
      if (ints)
        values.append(py::int_(std::stoll(v)));
      else if (nums)
        values.append(py::float_(std::strtod(v.c_str(), nullptr)));
      else
        values.append(py::str(v));
    }
    out[py::str(names[c])] = np.attr("array")(values, py::arg("dtype") = ints   ? "int64"
                                                                         : nums ? "float64"
                                                                                : "str");
  }
  return out;
}

py::dict read_table(const std::string& path) {
  return table_columns(value_or_raise(run::read_csv_table(path)));
}

py::dict episode_columns(const run::EvalPlan& plan, const run::SwarmEval& swarm,
                         const std::vector<EpisodeResult>& eps) {
  const size_t n = eps.size();
  auto agents = empty<int64_t>({static_cast<py::ssize_t>(n)});
  auto obstacles = empty<int64_t>({static_cast<py::ssize_t>(n)});
  auto seeds = empty<uint64_t>({static_cast<py::ssize_t>(n)});
  auto steps = empty<int64_t>({static_cast<py::ssize_t>(n)});
  auto collisions = empty<int64_t>({static_cast<py::ssize_t>(n)});
  auto safety = empty<double>({static_cast<py::ssize_t>(n)});
  auto reward = empty<double>({static_cast<py::ssize_t>(n)});
  auto success = empty<double>({static_cast<py::ssize_t>(n)});
  auto wall = empty<double>({static_cast<py::ssize_t>(n)});
  for (size_t k = 0; k < n; ++k) {
    const EpisodeResult& e = eps[k];
    agents.mutable_at(k) = e.agents;
    obstacles.mutable_at(k) = e.obstacles;
    seeds.mutable_at(k) = e.case_seed;
    steps.mutable_at(k) = e.steps;
    collisions.mutable_at(k) = e.metrics.collisions;
    safety.mutable_at(k) = e.metrics.safety_rate;
    reward.mutable_at(k) = e.metrics.reward;
    success.mutable_at(k) = e.metrics.success_rate;
    wall.mutable_at(k) = e.wall_seconds;
  }
  py::module_ np = py::module_::import("numpy");
  auto repeat = [&](const std::string& s) {
    return np.attr("full")(static_cast<py::ssize_t>(n), py::str(s));
  };
  py::dict d;
  d["env"] = repeat(plan.env_name);
  d["setting"] = repeat(swarm.setting);
  d["agents"] = agents;
  d["obstacles"] = obstacles;
  d["case_seed"] = seeds;
  d["method"] = repeat(swarm.method);
  d["steps"] = steps;
  d["safety_rate"] = safety;
  d["reward"] = reward;
  d["success_rate"] = success;
  d["collisions"] = collisions;
  d["wall_time_s"] = wall;
  return d;
}

// a fresh directory under the system's temporary directory, removed when this goes
struct TempDir {
  TempDir() {
    std::string t = (std::filesystem::temp_directory_path() / "camx-py-XXXXXX").string();
    if (!mkdtemp(t.data())) raise_message("cannot create a temporary directory", PyExc_OSError);
    path = t;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string path;
};

// evaluate(scenario=None, progress=None, **keys)
py::dict evaluate(const std::optional<py::object>& scenario, const py::object& progress,
                  const py::kwargs& kwargs) {
  run::EvalRequest request;
  if (scenario && !scenario->is_none()) request.scenario = path_or_str(*scenario, "scenario");
  request.flags = eval_options(kwargs, "evaluate");
  const bool keep = request.flags.out.has_value();
  std::optional<TempDir> tmp;
  if (!keep) {
    tmp.emplace();
    request.flags.out = tmp->path;
  }
  auto plan = value_or_raise(run::plan_eval(request));
  std::vector<std::string> warnings = plan.warnings;
  run::EvalOutcome outcome;
  const RunStatus st =
      run_long([&](const run::RunHooks& hooks) { return run::run_eval(plan, hooks, outcome); },
               progress, warnings);
  emit_warnings(warnings);
  raise_run(st);
  if (const run::SwarmEval* swarm = plan.swarm())
    return episode_columns(plan, *swarm, outcome.episodes);
  return table_columns(outcome.single_episodes);
}

// sweep(file, out=None, threads=None, shard=1, shards=1, force=False, rerun_changed=False,
//       progress=None)
py::dict sweep(const py::object& file, const std::optional<py::object>& out,
               std::optional<int> threads, int shard, int shards, bool force, bool rerun_changed,
               const py::object& progress) {
  run::SweepRequest request;
  request.file = path_or_str(file, "file");
  if (out && !out->is_none()) request.out = path_or_str(*out, "out");
  request.threads = threads;
  request.shard = shard;
  request.shards = shards;
  request.force = force;
  request.rerun_changed = rerun_changed;
  std::vector<std::string> warnings;
  std::string report;
  run::Table rows;
  const RunStatus st = run_long(
      [&](const run::RunHooks& hooks) { return run::run_sweep(request, hooks, report, &rows); },
      progress, warnings);
  emit_warnings(warnings);
  raise_run(st);
  return table_columns(rows);
}

}  // namespace

void bind_runs(py::module_& m) {
  m.def("evaluate", &evaluate, py::arg("scenario") = py::none(), py::kw_only(),
        py::arg("progress") = py::none(),
        "Runs an evaluation (a scenario file and/or its keys as keyword arguments) => the "
        "columns of episodes.csv as numpy arrays; files are written only when out= is given.");
  m.def("sweep", &sweep, py::arg("file"), py::kw_only(), py::arg("out") = py::none(),
        py::arg("threads") = py::none(), py::arg("shard") = 1, py::arg("shards") = 1,
        py::arg("force") = false, py::arg("rerun_changed") = false,
        py::arg("progress") = py::none(),
        "Runs (or resumes) a sweep file into its directory => the columns of episodes.csv.");
  m.def("read_table", &read_table, py::arg("path"), "A camx CSV file as a dict of columns.");
}

}  // namespace camx::python
