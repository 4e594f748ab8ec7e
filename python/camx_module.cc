// The `camx` Python module (pybind11): models, worlds, a vector env and runs over the engine.
// Bindings only: every number comes from core/, envs/ and the run library, as the command line's
// do; arrays cross as numpy (float32 for states, actions and features).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "cli/run/eval_plan.h"
#include "cli/run/eval_run.h"
#include "cli/run/hooks.h"
#include "cli/run/output.h"
#include "cli/run/sweep_file.h"
#include "cli/run/sweep_run.h"
#include "core/nn/cam_net.h"
#include "core/engine/engine.h"
#include "core/io/input_file.h"
#include "core/nn/mlp_cam.h"
#include "core/policy/method.h"
#include "core/io/safetensors.h"
#include "core/io/scenario.h"
#include "core/engine/vector_env.h"
#include "envs/registry.h"

namespace py = pybind11;

namespace camx::python {

namespace {

using run::RunStatus;

// ---- errors: the command line's messages as Python exceptions ----

[[noreturn]] void raise_message(const std::string& message, PyObject* kind = nullptr) {
  if (!kind) {
    // a missing input is FileNotFoundError, everything else the caller got wrong ValueError
    const bool missing = message.find(": no such file") != std::string::npos ||
                         message.find(": No such file") != std::string::npos ||
                         message.find(" does not exist") != std::string::npos ||
                         message.find(" is not there") != std::string::npos;
    kind = missing ? PyExc_FileNotFoundError : PyExc_ValueError;
  }
  PyErr_SetString(kind, message.c_str());
  throw py::error_already_set();
}

// a seed argument: a Python integer in [0, 2^64) (a negative or a float one is a ValueError
// naming it, not pybind's list of signatures)
uint64_t seed_arg(const py::object& o) {
  if (py::isinstance<py::int_>(o) && !py::isinstance<py::bool_>(o)) {
    const unsigned long long v = PyLong_AsUnsignedLongLong(o.ptr());
    if (!PyErr_Occurred()) return v;
    PyErr_Clear();
  }
  raise_message("seed must be an integer in [0, 2^64), got " + std::string(py::repr(o)));
}

template <class T>
T value_or_raise(Result<T> r) {
  if (!r) raise_message(r.error().message);
  return std::move(r.value());
}

void check_or_raise(const Status& st) {
  if (!st) raise_message(st.error().message);
}

void raise_run(const RunStatus& st) {
  if (st.ok()) return;
  if (st.code == run::kInterrupted) raise_message(st.message, PyExc_KeyboardInterrupt);
  if (st.code == run::kFailed) raise_message(st.message, PyExc_OSError);
  raise_message(st.message);
}

// ---- numpy helpers ----

template <class T>
using Array = py::array_t<T, py::array::c_style | py::array::forcecast>;

template <class T>
py::array_t<T> empty(std::vector<py::ssize_t> shape) {
  return py::array_t<T>(shape);
}

// a read-only view of `data` kept alive by `owner`
template <class T, class Owner>
py::array view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
               std::shared_ptr<Owner> owner) {
  auto* keep = new std::shared_ptr<Owner>(std::move(owner));
  py::capsule base(keep, [](void* p) { delete static_cast<std::shared_ptr<Owner>*>(p); });
  py::array a(py::dtype::of<T>(), shape, strides, data, base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// a writable C-order view of the first elements of `buffer` (which it keeps alive)
template <class T>
py::array_t<T> prefix_view(py::array_t<T>& buffer, std::vector<py::ssize_t> shape) {
  return py::array_t<T>(std::move(shape), buffer.mutable_data(), buffer);
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// the array has exactly these dimensions (-1: any), else ValueError naming it
void expect_shape(const py::array& a, const std::string& name, std::vector<py::ssize_t> want) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(want.size());
  for (size_t d = 0; ok && d < want.size(); ++d) ok = want[d] < 0 || a.shape(d) == want[d];
  if (ok) return;
  std::string w = "(";
  for (size_t d = 0; d < want.size(); ++d)
    w += (d ? ", " : "") + (want[d] < 0 ? std::string("any") : std::to_string(want[d]));
  w += want.size() == 1 ? ",)" : ")";
  raise_message(name + " has shape " + shape_text(a) + ", expected " + w);
}

// every value finite and, when bounded, within [-1, 1] (actions), else ValueError naming one
void check_values(const float* v, size_t n, const std::string& name, bool unit_box) {
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i]) || (unit_box && (v[i] < -1.0f || v[i] > 1.0f))) {
      raise_message(name + ": element " + std::to_string(i) + " (flat index) is " +
                    std::to_string(v[i]) + "; expected " +
                    (unit_box ? "a finite number in [-1, 1]" : "a finite number"));
    }
  }
}

// ---- keyword arguments as a scenario file's keys ----

std::string path_or_str(const py::handle& v, const std::string& key) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "__fspath__")) return py::str(v.attr("__fspath__")()).cast<std::string>();
  raise_message("key '" + key + "' must be a string, not " +
                std::string(py::str(v.get_type().attr("__name__"))));
}

template <class T>
void take_value(const py::handle& v, const std::string& key, std::optional<T>& field) {
  const std::string type = py::str(v.get_type().attr("__name__"));
  if constexpr (std::is_same_v<T, std::string>) {
    field = path_or_str(v, key);
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!py::isinstance<py::bool_>(v))
      raise_message("key '" + key + "' must be True or False, not " + type);
    field = v.cast<bool>();
  } else if constexpr (std::is_floating_point_v<T>) {
    if (py::isinstance<py::bool_>(v) ||
        !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)))
      raise_message("key '" + key + "' must be a number, not " + type);
    field = v.cast<double>();
  } else {
    if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v))
      raise_message("key '" + key + "' must be " + expected_kind<T>() + ", not " + type);
    try {
      field = v.cast<T>();
    } catch (const py::cast_error&) {
      raise_message("key '" + key + "' = " + std::string(py::str(v)) + " is out of range (" +
                    expected_kind<T>() + ")");
    }
  }
}

// kwargs => EvalOptions; unknown keys name the nearest valid one
EvalOptions eval_options(const py::kwargs& kwargs, const std::string& call) {
  EvalOptions o;
  std::vector<std::string> keys;
  EvalOptions::visit([&](const char* key, const char*, auto&) { keys.push_back(key); }, o);
  for (auto item : kwargs) {
    const std::string key = py::str(item.first);
    bool found = false;
    EvalOptions::visit(
        [&](const char* k, const char*, auto& field) {
          if (key != k) return;
          found = true;
          if (!item.second.is_none()) take_value(item.second, key, field);
        },
        o);
    if (!found) {
      const std::string near = nearest_key(key, keys);
      raise_message(call + ": unknown key '" + key + "'" +
                    (near.empty() ? "" : " (did you mean '" + near + "'?)"));
    }
  }
  return o;
}

// ---- long calls: the GIL released, progress reported, Ctrl-C stopping the run ----

// runs body on a thread of its own while this thread waits without the GIL, calling
// progress(done, total) about every 0.1 s; KeyboardInterrupt (or an exception from progress)
// sets the run's stop flag and is raised once the run has stopped
RunStatus run_long(const std::function<RunStatus(const run::RunHooks&)>& body,
                   const py::object& progress, std::vector<std::string>& warnings) {
  struct Shared {
    std::mutex m;
    const EngineProgress* watched = nullptr;
    int64_t total = 0;
  };
  auto shared = std::make_shared<Shared>();
  EngineProgress own;
  std::mutex warn_mutex;
  run::RunHooks hooks;
  hooks.progress = &own;
  hooks.warning = [&](const std::string& w) {
    std::lock_guard<std::mutex> lock(warn_mutex);
    warnings.push_back(w);
  };
  hooks.watch = [shared](const EngineProgress& p, int64_t total,
                         const std::string&) -> std::shared_ptr<void> {
    std::lock_guard<std::mutex> lock(shared->m);
    shared->watched = &p;
    shared->total = total;
    return std::shared_ptr<void>(nullptr, [shared](void*) {
      std::lock_guard<std::mutex> lock(shared->m);
      shared->watched = nullptr;
    });
  };
  RunStatus status;
  std::atomic<bool> finished{false};
  std::optional<py::error_already_set> pending;
  int64_t last_done = -1;
  auto report = [&](bool final_call) {
    if (progress.is_none() || pending) return;
    int64_t done = 0, total = 0;
    {
      std::lock_guard<std::mutex> lock(shared->m);
      if (!shared->watched) return;
      done = shared->watched->cases_done.load();
      total = shared->total;
    }
    if (done == last_done && !final_call) return;
    last_done = done;
    try {
      progress(done, total);
    } catch (py::error_already_set& e) {
      pending.emplace(std::move(e));
      own.stop = true;
    }
  };
  std::thread worker([&] {
    try {
      status = body(hooks);
    } catch (const std::exception& e) {  // never past the thread (that would abort Python)
      status = run::failed(e.what());
    }
    finished = true;
  });
  {
    py::gil_scoped_release release;
    while (!finished) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      py::gil_scoped_acquire gil;
      if (!pending && PyErr_CheckSignals() != 0) {
        pending.emplace();  // fetches the KeyboardInterrupt
        own.stop = true;
      }
      report(false);
    }
    worker.join();
  }
  if (pending) throw std::move(*pending);
  return status;
}

void emit_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1);
}

// ---- CSV tables read back as columns (sweeps, single-agent worlds) ----

py::dict read_table(const std::string& path) {
  const run::Table t = value_or_raise(run::read_csv_table(path));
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

py::dict episode_columns(const run::EvalPlan& plan, const std::vector<EpisodeResult>& eps) {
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
  d["setting"] = repeat(plan.swarm->setting);
  d["agents"] = agents;
  d["obstacles"] = obstacles;
  d["case_seed"] = seeds;
  d["method"] = repeat(plan.swarm->method);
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
  if (plan.swarm) return episode_columns(plan, outcome.episodes);
  return read_table((std::filesystem::path(plan.out) / "episodes.csv").string());
}

// sweep(file, out=None, threads=None, shard=1, shards=1, force=False, progress=None)
py::dict sweep(const py::object& file, const std::optional<py::object>& out,
               std::optional<int> threads, int shard, int shards, bool force,
               const py::object& progress) {
  run::SweepRequest request;
  request.file = path_or_str(file, "file");
  if (out && !out->is_none()) request.out = path_or_str(*out, "out");
  request.threads = threads;
  request.shard = shard;
  request.shards = shards;
  request.force = force;
  std::vector<std::string> warnings;
  std::string report;
  const RunStatus st =
      run_long([&](const run::RunHooks& hooks) { return run::run_sweep(request, hooks, report); },
               progress, warnings);
  emit_warnings(warnings);
  raise_run(st);
  // the rows the run wrote: in --out, else the file's out (as the runner chooses)
  std::string dir = request.out.value_or("");
  if (dir.empty()) dir = value_or_raise(run::read_sweep(request.file, false)).out;
  return read_table((std::filesystem::path(dir) / "episodes.csv").string());
}

// ---- models ----

struct Model {
  std::string path;
  std::optional<CamModel> cam;
  std::optional<MlpCam> mlp;

  const std::map<std::string, std::string>& metadata() const {
    return cam ? cam->metadata : mlp->metadata;
  }
};

Model load_model(const py::object& file) {
  Model m;
  m.path = path_or_str(file, "path");
  auto f = value_or_raise(read_safetensors(m.path));
  const auto kind = f.metadata.find("kind");
  if (kind != f.metadata.end() && kind->second == "mlp")
    m.mlp = value_or_raise(mlp_cam_from_tensors(f, m.path));
  else
    m.cam = value_or_raise(cam_model_from_tensors(f, m.path));
  return m;
}

TensorFile model_tensors(const Model& m) {
  return m.cam ? cam_model_to_tensors(*m.cam) : mlp_cam_to_tensors(*m.mlp);
}

py::dict parameters(const Model& m) {
  py::dict d;
  for (const auto& [key, t] : model_tensors(m).tensors) {
    std::vector<py::ssize_t> shape(t.shape.begin(), t.shape.end());
    py::array_t<float> a(shape);
    std::memcpy(a.mutable_data(), t.data.data(), t.data.size() * sizeof(float));
    d[py::str(key)] = a;
  }
  return d;
}

// save_model(path, parameters, env, threshold=0.0): the metadata from the shapes, every key
// checked as a loaded file's are, the file written atomically
Model save_model(const py::object& file, const py::dict& params, const std::string& env,
                 double threshold) {
  const std::string path = path_or_str(file, "path");
  if (!std::isfinite(threshold)) raise_message("threshold must be a finite number");
  TensorFile f;
  for (auto item : params) {
    const std::string key = py::str(item.first);
    py::object value = py::reinterpret_borrow<py::object>(item.second);
    // torch tensors and anything else array-like
    if (py::hasattr(value, "detach")) value = value.attr("detach")().attr("cpu")().attr("numpy")();
    Array<float> a = Array<float>::ensure(value);
    if (!a) raise_message("parameters['" + key + "'] is not an array of numbers");
    Tensor t;
    t.dtype = "F32";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) t.shape.push_back(a.shape(d));
    t.data.assign(a.data(), a.data() + a.size());
    f.tensors[key] = std::move(t);
  }
  auto shape = [&](const std::string& key, size_t d) -> int64_t {
    auto it = f.tensors.find(key);
    if (it == f.tensors.end() || it->second.shape.size() <= d)
      raise_message("parameters: missing key '" + key + "' (a 2-D weight)");
    return it->second.shape[d];
  };
  char thr[64];
  std::snprintf(thr, sizeof thr, "%.9g", threshold);
  f.metadata["env"] = env;
  f.metadata["threshold"] = thr;
  const bool mlp = f.tensors.count("net.0.weight") > 0;
  if (mlp) {
    const int64_t hidden = shape("net.0.weight", 0), in = shape("net.0.weight", 1);
    const World* w = find_world(env);
    if (!w || !w->single)
      raise_message("env '" + env + "': an MLP CAM (keys net.*) is for a single-agent world (" +
                    world_names_text() + ")");
    if (in <= w->single->feature_dim)
      raise_message("parameters['net.0.weight'] has " + std::to_string(in) +
                    " columns; expected the world's " + std::to_string(w->single->feature_dim) +
                    " features + action_dim");
    f.metadata["kind"] = "mlp";
    f.metadata["input_dim"] = std::to_string(w->single->feature_dim);
    f.metadata["action_dim"] = std::to_string(in - w->single->feature_dim);
    f.metadata["hidden"] = std::to_string(hidden);
  } else {
    const int64_t hidden = shape("embed.0.weight", 0);
    int layers = 0;
    while (f.tensors.count("edge_mlps." + std::to_string(layers) + ".0.weight")) ++layers;
    f.metadata["hidden"] = std::to_string(hidden);
    f.metadata["layers"] = std::to_string(layers);
    f.metadata["edge_dim"] = std::to_string(shape("edge_embed.0.weight", 1));
    const int64_t field_in = shape("field.0.weight", 1);
    if (field_in <= hidden)
      raise_message("parameters['field.0.weight'] has " + std::to_string(field_in) +
                    " columns; expected hidden + action_dim with hidden " + std::to_string(hidden) +
                    " (the rows of embed.0.weight)");
    f.metadata["action_dim"] = std::to_string(field_in - hidden);
  }
  Model m;
  m.path = path;
  if (mlp) {
    m.mlp = value_or_raise(mlp_cam_from_tensors(f, "parameters"));
  } else {
    m.cam = value_or_raise(cam_model_from_tensors(f, "parameters"));
    const Env* e = find_env(env);
    if (!e) raise_message("env '" + env + "' is not a swarm env (" + world_names_text() + ")");
    check_or_raise(model_fits_env(*m.cam, e->spec()));
  }
  check_or_raise(write_safetensors(path, model_tensors(m)));
  return m;
}

// phi of graphs given as arrays: each graph one subgraph of its edges
py::array_t<float> model_phi(const Model& m, const py::object& x, const py::object& type_obj,
                             const py::object& actions_obj, const py::object& offsets_obj,
                             int threads) {
  if (m.mlp) {
    // an MLP CAM: x is (G, F) features, actions (G, K, A) or (K, A)
    const MlpParams<float>& p = m.mlp->p;
    Array<float> f = Array<float>::ensure(x);
    Array<float> a = Array<float>::ensure(actions_obj);
    if (!f || !a) raise_message("features and actions must be arrays of numbers");
    expect_shape(f, "features", {-1, p.input_dim});
    const py::ssize_t G = f.shape(0);
    const bool shared = a.ndim() == 2;
    if (shared)
      expect_shape(a, "actions", {-1, p.action_dim});
    else
      expect_shape(a, "actions", {G, -1, p.action_dim});
    const py::ssize_t K = shared ? a.shape(0) : a.shape(1);
    check_values(f.data(), f.size(), "features", false);
    check_values(a.data(), a.size(), "actions", false);
    auto out = empty<float>({G, K});
    float* o = out.mutable_data();
    const float *fp = f.data(), *ap = a.data();
    {
      py::gil_scoped_release release;
      std::vector<MlpScratch> scratch(worker_slots(threads));
      parallel_workers(static_cast<int>(G), threads, [&](int g, int w) {
        mlp_cam_phi(p, fp + static_cast<size_t>(g) * p.input_dim,
                    ap + (shared ? 0 : static_cast<size_t>(g) * K * p.action_dim),
                    static_cast<int>(K), o + static_cast<size_t>(g) * K, scratch[w]);
      });
    }
    return out;
  }
  const CamModel& c = *m.cam;
  Array<float> feat = Array<float>::ensure(x);
  Array<uint8_t> type = Array<uint8_t>::ensure(type_obj);
  Array<float> a = Array<float>::ensure(actions_obj);
  if (!feat || !type || !a) raise_message("edge_attr, edge_type and actions must be arrays");
  expect_shape(feat, "edge_attr", {-1, c.edge_dim});
  const py::ssize_t T = feat.shape(0);
  expect_shape(type, "edge_type", {T});
  for (py::ssize_t e = 0; e < T; ++e)
    if (type.data()[e] > kObstacleEdge)
      raise_message("edge_type[" + std::to_string(e) + "] is " + std::to_string(type.data()[e]) +
                    "; expected 0 (agent) or 1 (obstacle)");
  std::vector<int64_t> off = {0, static_cast<int64_t>(T)};
  const bool one = offsets_obj.is_none();
  if (!one) {
    Array<int64_t> o = Array<int64_t>::ensure(offsets_obj);
    if (!o) raise_message("offsets must be an array of integers");
    expect_shape(o, "offsets", {-1});
    off.assign(o.data(), o.data() + o.size());
    if (off.size() < 2 || off.front() != 0 || off.back() != T)
      raise_message("offsets must start at 0 and end at the number of edges (" + std::to_string(T) +
                    ")");
    for (size_t g = 1; g < off.size(); ++g)
      if (off[g] < off[g - 1])
        raise_message("offsets must not decrease (at " + std::to_string(g) + ")");
  }
  const py::ssize_t G = static_cast<py::ssize_t>(off.size()) - 1;
  const bool shared = a.ndim() == 2;
  if (shared)
    expect_shape(a, "actions", {-1, c.action_dim});
  else
    expect_shape(a, "actions", {G, -1, c.action_dim});
  const py::ssize_t K = shared ? a.shape(0) : a.shape(1);
  check_values(feat.data(), feat.size(), "edge_attr", false);
  check_values(a.data(), a.size(), "actions", false);
  auto out = empty<float>(one ? std::vector<py::ssize_t>{K} : std::vector<py::ssize_t>{G, K});
  float* o = out.mutable_data();
  const float *fp = feat.data(), *ap = a.data();
  const uint8_t* tp = type.data();
  {
    py::gil_scoped_release release;
    std::vector<PhiScratch> scratch(worker_slots(threads));
    parallel_workers(static_cast<int>(G), threads, [&](int g, int w) {
      const int n = static_cast<int>(off[g + 1] - off[g]);
      Subgraphs sg;
      decompose_none(n, sg);
      subgraphs_phi(c, fp + static_cast<size_t>(off[g]) * c.edge_dim, tp + off[g], n, sg,
                    ap + (shared ? 0 : static_cast<size_t>(g) * K * c.action_dim),
                    static_cast<int>(K), scratch[w], o + static_cast<size_t>(g) * K);
    });
  }
  return out;
}

// ---- worlds and the vector env ----

// an env's scenes as an evaluation plans them: the keys checked with the command line's
// messages (method greedy: no model is read)
struct Scenes {
  run::EvalPlan plan;
  const Env& env() const { return *plan.swarm->env; }
};

Scenes plan_scenes(const std::string& env, int batch, const py::kwargs& kwargs,
                   const std::string& call) {
  // the scenes are the cases of an evaluation, whose count has the same bounds
  if (batch < 1 || batch > run::kMaxCases)
    raise_message(call + ": num_envs must be in [1, " + std::to_string(run::kMaxCases) + "], got " +
                  std::to_string(batch));
  run::EvalRequest request;
  request.flags = eval_options(kwargs, call);
  for (const char* k : {"method", "model", "cases", "candidates", "threshold", "out", "video",
                        "video_case", "seed"}) {
    if (kwargs.contains(k))
      raise_message(call + ": key '" + k +
                    "' is not a scene's (env, setting, agents, obstacles, size, density, "
                    "max_steps, threads, urdf, package_path)");
  }
  request.flags.env = env;
  request.flags.method = "greedy";
  request.flags.cases = batch;
  Scenes s{value_or_raise(run::plan_eval(request))};
  if (!s.plan.swarm)
    raise_message(call + ": '" + env + "' is a single-agent world; " + call +
                  " runs the swarm envs (" +
                  [] {
                    std::string n;
                    for (const auto& e : env_names()) n += (n.empty() ? "" : ", ") + e;
                    return n;
                  }() +
                  "); evaluate() runs every world");
  for (const std::string& w : s.plan.warnings) PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1);
  return s;
}

const Method& method_of(const std::string& name, const EnvSpec& spec, int agents, bool cam_only) {
  const Method& m = *value_or_raise(find_method(name));
  if (m.learned())
    raise_message("method '" + name + "': the learned baselines run in evaluate() and sweep()");
  if (cam_only && !m.uses_cam())
    raise_message("method '" + name + "': phi is scored by the CAM methods (cam, cam-nodecomp)");
  check_or_raise(method_applies(m, spec, agents));
  return m;
}

const CamModel* cam_of(const Model* model, const Method& m, const EnvSpec& spec) {
  if (!m.uses_cam()) return nullptr;
  if (!model || !model->cam)
    raise_message(std::string("method '") + m.name() + "' needs a CAM model (load_model)");
  check_or_raise(model_fits_env(*model->cam, spec));
  return &*model->cam;
}

class PyVectorEnv {
 public:
  PyVectorEnv(const std::string& env, int num_envs, bool autoreset, const py::kwargs& kwargs,
              const std::string& call)
      : scenes_(std::make_shared<Scenes>(plan_scenes(env, num_envs, kwargs, call))) {
    const EvalConfig& cfg = scenes_->plan.swarm->config;
    VectorEnvConfig vc;
    vc.scene = cfg.scene;
    vc.batch = num_envs;
    vc.max_steps = cfg.max_steps;
    vc.threads = cfg.threads;
    vc.task = cfg.task;
    vc.autoreset = autoreset;
    vec_ = std::make_unique<VectorEnv>(scenes_->env(), vc);
  }

  const EnvSpec& spec() const { return vec_->env().spec(); }
  int B() const { return vec_->batch(); }
  int N() const { return vec_->agents(); }

  void reset(uint64_t seed) {
    Status st = Ok{};
    {
      py::gil_scoped_release release;
      st = vec_->reset(seed);
    }
    check_or_raise(st);
  }

  void step(const py::object& actions_obj) {
    Array<float> a = Array<float>::ensure(actions_obj);
    if (!a) raise_message("actions must be an array of numbers");
    if (B() == 1 && a.ndim() == 2 && single_)
      expect_shape(a, "actions", {N(), spec().action_dim});
    else
      expect_shape(a, "actions", {B(), N(), spec().action_dim});
    check_values(a.data(), a.size(), "actions", true);
    if (!vec_->started()) raise_message("step() before reset()");
    Status st = Ok{};
    {
      py::gil_scoped_release release;
      // the edge features are written once, straight into the observation arrays
      st = vec_->step(a.data(), /*features=*/false);
    }
    check_or_raise(st);
  }

  // the engine's choice of a method at the current states
  py::array_t<float> policy_actions(const Model* model, const std::string& method,
                                    std::optional<int> candidates) {
    if (!vec_->started()) raise_message("policy_actions() before reset()");
    const Method& m = method_of(method, spec(), N(), false);
    PolicyConfig pc = scenes_->plan.swarm->config.policy;
    pc.method = &m;
    if (candidates) {
      if (*candidates < 1 || *candidates > 1000000)
        raise_message("candidates must be in 1 .. 1000000, not " + std::to_string(*candidates));
      pc.candidates = *candidates;
    }
    const CamModel* cam = cam_of(model, m, spec());
    auto out = empty<float>({B(), N(), spec().action_dim});
    float* o = out.mutable_data();
    {
      py::gil_scoped_release release;
      vec_->policy_actions(cam, pc, o);
    }
    if (single_) return out.attr("reshape")(N(), spec().action_dim).cast<py::array_t<float>>();
    return out;
  }

  py::array_t<float> phi(const Model& model, const py::object& actions_obj,
                         const std::string& method) {
    if (!vec_->started()) raise_message("phi() before reset()");
    const Method& m = method_of(method, spec(), N(), true);
    const CamModel* cam = cam_of(&model, m, spec());
    Array<float> a = Array<float>::ensure(actions_obj);
    if (!a) raise_message("actions must be an array of numbers");
    const int A = spec().action_dim;
    // (B, N, K, A), (N, K, A) for one world, or (K, A) for every agent
    py::ssize_t K = 0;
    Array<float> full;
    if (a.ndim() == 2) {
      expect_shape(a, "actions", {-1, A});
      K = a.shape(0);
      full = Array<float>::ensure(py::module_::import("numpy")
                                      .attr("broadcast_to")(a, py::make_tuple(B(), N(), K, A))
                                      .attr("copy")());
    } else if (single_ && a.ndim() == 3) {
      expect_shape(a, "actions", {N(), -1, A});
      K = a.shape(1);
      full = a;
    } else {
      expect_shape(a, "actions", {B(), N(), -1, A});
      K = a.shape(2);
      full = a;
    }
    check_values(full.data(), full.size(), "actions", false);
    auto out = empty<float>(single_ ? std::vector<py::ssize_t>{N(), K}
                                    : std::vector<py::ssize_t>{B(), N(), K});
    float* o = out.mutable_data();
    const float* ap = full.data();
    {
      py::gil_scoped_release release;
      vec_->phi(*cam, m, scenes_->plan.swarm->config.policy.limits, ap, static_cast<int>(K), o);
    }
    return out;
  }

  // the obstacles of every slot's episode, batched: (M, 2) and offsets (B + 1)
  py::tuple obstacles() {
    const int B = this->B();
    auto off = empty<int64_t>({B + 1});
    int64_t* oo = off.mutable_data();
    oo[0] = 0;
    for (int b = 0; b < B; ++b) oo[b + 1] = oo[b] + vec_->episode(b).n_obstacles;
    auto obstacle = empty<float>({static_cast<py::ssize_t>(oo[B]), 2});
    float* ob = obstacle.mutable_data();
    for (int b = 0; b < B; ++b) {
      const Episode& ep = vec_->episode(b);
      for (int k = 0; k < ep.n_obstacles; ++k) {
        ob[(oo[b] + k) * 2] = ep.obstacle_x()[k];
        ob[(oo[b] + k) * 2 + 1] = ep.obstacle_y()[k];
      }
    }
    return py::make_tuple(obstacle, off);
  }

  // Observation arrays are reused once nothing outside holds them (every view, copy-free
  // consumer or variable keeps a reference to its array), so a step writes into memory that is
  // already mapped instead of fresh pages; two sets alternate, since the caller still holds
  // the last step's while the next one is written. The edge arrays have a capacity and are
  // handed out as slices.
  struct ObsBuffers {
    bool made = false;
    py::ssize_t capacity = 0;
    py::array_t<float> state, goal;
    py::array_t<float> attr;     // (capacity x E) flat
    py::array_t<uint8_t> type;   // (capacity)
    py::array_t<int64_t> index;  // (2 x capacity) flat: senders of the T edges, then receivers
    py::array_t<int64_t> offset;
    bool free() const {
      return made && state.ref_count() == 1 && goal.ref_count() == 1 && attr.ref_count() == 1 &&
             type.ref_count() == 1 && index.ref_count() == 1 && offset.ref_count() == 1;
    }
  };
  // a set nothing outside holds (or a fresh one)
  ObsBuffers& obs_buffers() {
    for (ObsBuffers& o : obs_)
      if (o.free()) return o;
    ObsBuffers& o = obs_[next_obs_];
    next_obs_ = (next_obs_ + 1) % 2;
    const int B = this->B(), N = this->N();
    o.made = true;
    o.capacity = -1;
    o.state = empty<float>({B, N, spec().state_dim});
    o.goal = empty<float>({B, N, spec().pos_dim});
    o.offset = empty<int64_t>({static_cast<py::ssize_t>(B) * N + 1});
    return o;
  }
  void reserve_edges(ObsBuffers& o, py::ssize_t T) {
    if (o.capacity >= T) return;
    o.capacity = std::max<py::ssize_t>(T + T / 4, 64);
    o.attr = empty<float>({o.capacity * spec().edge_dim});
    o.type = empty<uint8_t>({o.capacity});
    o.index = empty<int64_t>({2 * o.capacity});
  }
  ObsBuffers obs_[2];
  int next_obs_ = 0;

  // slot b's states and goals into the batch arrays
  void write_states(int b, ObsBuffers& o) const {
    const int N = this->N(), S = spec().state_dim, P = spec().pos_dim;
    float *st = o.state.mutable_data(), *gl = o.goal.mutable_data();
    const Episode& ep = vec_->episode(b);
    const size_t base = static_cast<size_t>(b) * N;
    for (int s = 0; s < S; ++s) {
      const float* row = ep.var(s);
      for (int i = 0; i < N; ++i) st[(base + i) * S + s] = row[i];
    }
    for (int d = 0; d < P; ++d) {
      const float* row = ep.goal_dim(d);
      for (int i = 0; i < N; ++i) gl[(base + i) * P + d] = row[i];
    }
  }

  // slot b's edges at the batch's edge and obstacle offsets e0 and m0: features, types,
  // senders (PyG's batched indices: among the batch's agents or obstacles) and its agents' edge
  // offsets
  void write_edges(int b, ObsBuffers& o, int64_t e0, int64_t m0) const {
    const int N = this->N(), E = spec().edge_dim;
    const SwarmGraph& g = vec_->graph(b);
    const int n = g.n_edges;
    vec_->env().write_features(vec_->episode(b), g, o.attr.mutable_data() + e0 * E);
    std::memcpy(o.type.mutable_data() + e0, g.type.data(), n);
    const int64_t agents0 = static_cast<int64_t>(b) * N;
    const uint8_t* type = g.type.data();
    const int* source = g.source.data();
    int64_t* send = o.index.mutable_data() + e0;
    for (int e = 0; e < n; ++e) send[e] = (type[e] == kAgentEdge ? agents0 : m0) + source[e];
    int64_t* of = o.offset.mutable_data() + agents0;
    for (int i = 0; i < N; ++i) of[i] = e0 + g.offset[i];
  }
  // ... and their receivers, in the second row of the (2, T) edge index
  void write_receivers(int b, ObsBuffers& o, int64_t e0, int64_t T) const {
    const int N = this->N();
    const SwarmGraph& g = vec_->graph(b);
    const int64_t agents0 = static_cast<int64_t>(b) * N;
    int64_t* recv = o.index.mutable_data() + T + e0;
    for (int i = 0; i < N; ++i)
      for (int e = g.offset[i]; e < g.offset[i + 1]; ++e) recv[e] = agents0 + i;
  }

  // observations: every slot's state, goals and graph, batched (the obstacles are static within
  // an episode: obstacles())
  py::dict observations() {
    const int B = this->B(), N = this->N(), E = spec().edge_dim;
    std::vector<int64_t> edge_off(B + 1, 0), obst_off(B + 1, 0);
    for (int b = 0; b < B; ++b) {
      edge_off[b + 1] = edge_off[b] + vec_->graph(b).n_edges;
      obst_off[b + 1] = obst_off[b] + vec_->episode(b).n_obstacles;
    }
    const py::ssize_t T = edge_off[B];
    ObsBuffers& o = obs_buffers();
    reserve_edges(o, T);
    {
      py::gil_scoped_release release;
      vec_->for_each_slot([&](int b) {
        write_states(b, o);
        write_edges(b, o, edge_off[b], obst_off[b]);
        write_receivers(b, o, edge_off[b], T);
      });
    }
    o.offset.mutable_data()[static_cast<size_t>(B) * N] = T;
    py::dict d;
    d["state"] = o.state;
    d["goal"] = o.goal;
    // contiguous views of the buffers' first edges
    d["edge_attr"] = prefix_view(o.attr, {T, E});
    d["edge_type"] = prefix_view(o.type, {T});
    d["edge_index"] = prefix_view(o.index, {2, T});
    d["edge_offset"] = o.offset;
    return d;
  }
  // every slot's rewards, flags and ended episodes' metrics
  struct Flags {
    py::array_t<float> reward;
    py::array_t<bool> danger, at_goal, term, trunc, restarted;
    py::array_t<uint64_t> seed;
    py::array_t<int64_t> step;
    py::array_t<double> safety, ep_reward, success;
    Flags(int B, int N)
        : reward(empty<float>({B, N})),
          danger(empty<bool>({B, N})),
          at_goal(empty<bool>({B, N})),
          term(empty<bool>({B})),
          trunc(empty<bool>({B})),
          restarted(empty<bool>({B})),
          seed(empty<uint64_t>({B})),
          step(empty<int64_t>({B})),
          safety(empty<double>({B})),
          ep_reward(empty<double>({B})),
          success(empty<double>({B})) {}
    py::tuple tuple() const {
      py::dict info;
      info["danger"] = danger;
      info["at_goal"] = at_goal;
      info["case_seed"] = seed;
      info["step"] = step;
      info["restarted"] = restarted;
      info["episode_safety_rate"] = safety;
      info["episode_reward"] = ep_reward;
      info["episode_success_rate"] = success;
      return py::make_tuple(reward, term, trunc, info);
    }
  };
  // slot b's into f
  void write_flags(int b, Flags& f) const {
    const int N = this->N();
    const size_t base = static_cast<size_t>(b) * N;
    std::memcpy(f.reward.mutable_data() + base, vec_->reward(b), sizeof(float) * N);
    const uint8_t *d = vec_->danger(b), *g = vec_->at_goal(b);
    bool *dg = f.danger.mutable_data() + base, *ag = f.at_goal.mutable_data() + base;
    for (int i = 0; i < N; ++i) {
      dg[i] = d[i] != 0;
      ag[i] = g[i] != 0;
    }
    const bool te = vec_->terminated(b), tr = vec_->truncated(b);
    f.term.mutable_data()[b] = te;
    f.trunc.mutable_data()[b] = tr;
    f.restarted.mutable_data()[b] = vec_->restarted(b);
    f.seed.mutable_data()[b] = vec_->case_seed(b);
    f.step.mutable_data()[b] = vec_->steps(b);
    const double nan = std::nan("");
    double *sf = f.safety.mutable_data() + b, *er = f.ep_reward.mutable_data() + b,
           *sc = f.success.mutable_data() + b;
    *sf = *er = *sc = nan;
    if (te || tr) {
      const EpisodeMetrics m = vec_->metrics(b);
      *sf = m.safety_rate;
      *er = m.reward;
      *sc = m.success_rate;
    }
  }

  py::tuple flags() {
    Flags f(B(), N());
    for (int b = 0; b < B(); ++b) write_flags(b, f);
    return f.tuple();
  }

  // steps n times with the same actions, nothing returned to Python: the engine's own stepping
  // for the benchmark of the bindings' cost; seconds taken
  double step_native(const py::object& actions_obj, int n) {
    Array<float> a = Array<float>::ensure(actions_obj);
    expect_shape(a, "actions", {B(), N(), spec().action_dim});
    check_values(a.data(), a.size(), "actions", true);
    if (!vec_->started()) raise_message("step_native() before reset()");
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n; ++k) check_or_raise_nogil(vec_->step(a.data()));
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  std::shared_ptr<Scenes> scenes_;
  std::unique_ptr<VectorEnv> vec_;
  bool single_ = false;  // a World: one slot, arrays without the batch dimension

 private:
  static void check_or_raise_nogil(const Status& st) {
    if (!st) {
      py::gil_scoped_acquire gil;
      raise_message(st.error().message);
    }
  }
};

py::dict spec_dict(const EnvSpec& s) {
  py::dict d;
  d["name"] = s.name;
  d["state_dim"] = s.state_dim;
  d["pos_dim"] = s.pos_dim;
  d["action_dim"] = s.action_dim;
  d["edge_dim"] = s.edge_dim;
  d["radius"] = s.radius;
  d["danger_dist"] = s.danger_dist;
  d["goal_dist"] = s.goal_dist;
  d["state_names"] = s.state_names;
  d["action_names"] = s.action_names;
  d["settings"] = s.settings;
  d["default_setting"] = s.default_setting;
  d["learned_baselines"] = s.learned_baselines;
  return d;
}

// a World is a vector env of one slot without autoreset, its arrays without the batch dimension
struct PyWorld : PyVectorEnv {
  using PyVectorEnv::PyVectorEnv;
};

// World.from_arrays(env, state, goal=None, obstacles=None, map_size=None, seed=0, **keys)
std::unique_ptr<PyWorld> world_from_arrays(const std::string& env, const py::object& state_obj,
                                           const py::object& goal_obj,
                                           const py::object& obstacles_obj,
                                           std::optional<double> map_size,
                                           const py::object& seed_obj, py::kwargs kw) {
  const uint64_t seed = seed_arg(seed_obj);
  const Env* e = find_env(env);
  if (!e) raise_message("unknown env '" + env + "' (the swarm envs: " + world_names_text() + ")");
  const EnvSpec& sp = e->spec();
  Array<float> st = Array<float>::ensure(state_obj);
  if (!st) raise_message("state must be an array of numbers");
  expect_shape(st, "state", {-1, sp.state_dim});
  const py::ssize_t N = st.shape(0);
  if (N < 1) raise_message("state: a scene needs at least one agent");
  check_values(st.data(), st.size(), "state", false);
  std::vector<float> state(static_cast<size_t>(N) * sp.state_dim),
      goal(static_cast<size_t>(N) * sp.pos_dim), obst;
  for (py::ssize_t i = 0; i < N; ++i)
    for (int s = 0; s < sp.state_dim; ++s) state[s * N + i] = st.data()[i * sp.state_dim + s];
  if (goal_obj.is_none()) {
    std::copy(state.begin(), state.begin() + goal.size(), goal.begin());
  } else {
    Array<float> g = Array<float>::ensure(goal_obj);
    if (!g) raise_message("goal must be an array of numbers");
    expect_shape(g, "goal", {N, sp.pos_dim});
    check_values(g.data(), g.size(), "goal", false);
    for (py::ssize_t i = 0; i < N; ++i)
      for (int d = 0; d < sp.pos_dim; ++d) goal[d * N + i] = g.data()[i * sp.pos_dim + d];
  }
  float extent = 1.0f;
  for (float v : state) extent = std::max(extent, v);
  if (!obstacles_obj.is_none()) {
    Array<float> o = Array<float>::ensure(obstacles_obj);
    if (!o) raise_message("obstacles must be an array of numbers");
    expect_shape(o, "obstacles", {-1, 2});
    check_values(o.data(), o.size(), "obstacles", false);
    const py::ssize_t M = o.shape(0);
    obst.resize(2 * M);
    for (py::ssize_t k = 0; k < M; ++k) {
      obst[k] = o.data()[2 * k];
      obst[M + k] = o.data()[2 * k + 1];
      extent = std::max({extent, obst[k], obst[M + k]});
    }
  }
  if (map_size && !(std::isfinite(*map_size) && *map_size > 0))
    raise_message("map_size must be a positive number");
  if (!kw.contains("agents")) kw["agents"] = N;
  auto w = std::make_unique<PyWorld>(env, 1, false, kw, "World");
  w->single_ = true;
  auto ep =
      value_or_raise(e->given_scene(std::move(state), std::move(goal), std::move(obst),
                                    static_cast<float>(map_size.value_or(std::ceil(extent)))));
  std::vector<Episode> scenes;
  scenes.push_back(std::move(ep));
  check_or_raise(w->vec_->reset(seed, std::move(scenes)));
  return w;
}

}  // namespace

}  // namespace camx::python

PYBIND11_MODULE(camx, m) {
  using namespace camx;
  using namespace camx::python;
  m.doc() =
      "camx: Control Admissibility Models for multi-agent navigation (the engine from Python)";
  m.attr("__version__") = CAMX_VERSION;

  m.def(
      "worlds",
      [] {
        std::vector<std::string> n;
        for (const World& w : camx::worlds()) n.push_back(w.name);
        return n;
      },
      "Every world's name: the swarm envs, then the single-agent worlds.");
  m.def("envs", &env_names, "The swarm envs' names (World and VectorEnv run these).");
  m.def(
      "env_spec",
      [](const std::string& name) {
        const Env* e = find_env(name);
        if (!e)
          raise_message("unknown env '" + name + "' (the swarm envs: " + world_names_text() + ")");
        return spec_dict(e->spec());
      },
      py::arg("env"), "An env's sizes and names as a dict.");

  py::class_<Model>(m, "Model", "A CAM (graph network) or MLP CAM loaded from a .safetensors file.")
      .def_property_readonly("kind", [](const Model& x) { return x.cam ? "cam" : "mlp"; })
      .def_property_readonly("path", [](const Model& x) { return x.path; })
      .def_property_readonly("env", [](const Model& x) { return x.cam ? x.cam->env : x.mlp->env; })
      .def_property_readonly(
          "threshold", [](const Model& x) { return x.cam ? x.cam->threshold : x.mlp->threshold; })
      .def_property_readonly("hidden",
                             [](const Model& x) { return x.cam ? x.cam->hidden : x.mlp->p.hidden; })
      .def_property_readonly("layers", [](const Model& x) { return x.cam ? x.cam->layers : 2; })
      .def_property_readonly("edge_dim", [](const Model& x) { return x.cam ? x.cam->edge_dim : 0; })
      .def_property_readonly("input_dim",
                             [](const Model& x) { return x.mlp ? x.mlp->p.input_dim : 0; })
      .def_property_readonly(
          "action_dim",
          [](const Model& x) { return x.cam ? x.cam->action_dim : x.mlp->p.action_dim; })
      .def_property_readonly("metadata", [](const Model& x) { return x.metadata(); })
      .def("parameters", &parameters,
           "The network's tensors as a dict of float32 arrays, in the reference's state-dict keys.")
      .def("phi", &model_phi, py::arg("edge_attr"), py::arg("edge_type") = py::none(),
           py::arg("actions"), py::arg("offsets") = py::none(), py::arg("threads") = 0,
           "phi of graphs and actions.\n\nCAM: edge_attr (T, E) float32, edge_type (T,) 0 agent / "
           "1 obstacle, offsets (G+1,) int64 (graph g's edges are offsets[g]:offsets[g+1]; None: "
           "one graph of all edges), actions (K, A) for every graph or (G, K, A) => (G, K), or "
           "(K,) without offsets. Each graph is scored as one subgraph (no decomposition).\n"
           "MLP CAM: edge_attr holds the features (G, F); edge_type unused.")
      .def("__repr__", [](const Model& x) {
        return "<camx.Model " + std::string(x.cam ? "cam" : "mlp") +
               " env=" + (x.cam ? x.cam->env : x.mlp->env) + " path=" + x.path + ">";
      });
  m.def("load_model", &load_model, py::arg("path"),
        "Loads a CAM or MLP CAM file, every key, shape and number checked.");
  m.def("save_model", &save_model, py::arg("path"), py::arg("parameters"), py::arg("env"),
        py::arg("threshold") = 0.0,
        "Writes a model from a dict of arrays (numpy or torch) in the reference's state-dict "
        "keys; the metadata comes from the shapes. Returns the model as loaded.");

  py::class_<PyVectorEnv>(m, "VectorEnv",
                          "num_envs episodes of one swarm env, stepped in parallel "
                          "(Gymnasium-style vector API; next-step autoreset).")
      .def(py::init([](const std::string& env, int num_envs, const py::kwargs& kw) {
             return std::make_unique<PyVectorEnv>(env, num_envs, true, kw, "VectorEnv");
           }),
           py::arg("env"), py::arg("num_envs"))
      .def_property_readonly("num_envs", &PyVectorEnv::B)
      .def_property_readonly("num_agents", &PyVectorEnv::N)
      .def_property_readonly("spec", [](const PyVectorEnv& v) { return spec_dict(v.spec()); })
      .def(
          "reset",
          [](PyVectorEnv& v, const py::object& seed) {
            v.reset(seed.is_none() ? 0 : seed_arg(seed));
            py::tuple f = v.flags();
            py::dict info = f[3];
            info["reward"] = f[0];  // the first state's share of the episode reward
            return py::make_tuple(v.observations(), info);
          },
          py::arg("seed") = py::none(),
          "=> (observations, info); slot b runs case seed seed + b (then seed + b + B, ...).")
      .def(
          "step",
          [](PyVectorEnv& v, const py::object& actions) {
            v.step(actions);
            py::tuple f = v.flags();
            return py::make_tuple(v.observations(), f[0], f[1], f[2], f[3]);
          },
          py::arg("actions"),
          "actions (B, N, A) in [-1, 1] => (observations, rewards (B, N), terminated (B,), "
          "truncated (B,), info)")
      .def("obstacles", &PyVectorEnv::obstacles,
           "=> (obstacle (M, 2), obstacle_offset (B+1,)): slot b's are obstacle[offset[b]:"
           "offset[b+1]], the senders of its obstacle edges")
      .def("policy_actions", &PyVectorEnv::policy_actions, py::arg("model") = py::none(),
           py::arg("method") = "cam", py::arg("candidates") = py::none(),
           "The engine's action choice at the current states (B, N, A), as camx eval makes it.")
      .def("phi", &PyVectorEnv::phi, py::arg("model"), py::arg("actions"),
           py::arg("method") = "cam",
           "The composed phi the policy scores: actions (B, N, K, A) or (K, A) => (B, N, K).")
      .def("step_native", &PyVectorEnv::step_native, py::arg("actions"), py::arg("steps"),
           "Benchmark: steps `steps` times with the same actions in C++; returns the seconds.");

  py::class_<PyWorld>(m, "World",
                      "One episode of a swarm env; state, goals and obstacles as views.")
      .def(py::init([](const std::string& env, const py::object& seed, const py::kwargs& kw) {
             auto w = std::make_unique<PyWorld>(env, 1, false, kw, "World");
             w->single_ = true;
             w->reset(seed_arg(seed));
             return w;
           }),
           py::arg("env"), py::arg("seed") = 0)
      .def_static("from_arrays", &world_from_arrays, py::arg("env"), py::arg("state"),
                  py::arg("goal") = py::none(), py::arg("obstacles") = py::none(),
                  py::arg("map_size") = py::none(), py::arg("seed") = 0,
                  "A world of a given scene: state (N, S), goal (N, P) (None: the starts), "
                  "obstacles (M, 2); seed is the case seed of the candidates and subgraphs.")
      .def(
          "reset", [](PyWorld& w, const py::object& seed) { w.reset(seed_arg(seed)); },
          py::arg("seed") = 0, "A fresh drawn scene of case seed `seed`.")
      .def_property_readonly("spec", [](const PyWorld& v) { return spec_dict(v.spec()); })
      .def_property_readonly("num_agents", &PyVectorEnv::N)
      .def_property_readonly("case_seed", [](const PyWorld& w) { return w.vec_->case_seed(0); })
      .def_property_readonly("steps", [](const PyWorld& w) { return w.vec_->steps(0); })
      .def_property_readonly("map_size",
                             [](const PyWorld& w) { return w.vec_->episode(0).map_size; })
      .def_property_readonly(
          "state",
          [](const PyWorld& w) {
            auto ep = w.vec_->shared_episode(0);
            const py::ssize_t N = ep->n_agents, S = ep->state_dim;
            return view(ep->state.data(), {N, S}, {4, 4 * N}, ep);
          },
          "(N, S) float32, a read-only view of the live state")
      .def_property_readonly(
          "goal",
          [](const PyWorld& w) {
            auto ep = w.vec_->shared_episode(0);
            const py::ssize_t N = ep->n_agents, P = ep->pos_dim;
            return view(ep->goal.data(), {N, P}, {4, 4 * N}, ep);
          },
          "(N, P) float32 view")
      .def_property_readonly(
          "obstacles",
          [](const PyWorld& w) {
            auto ep = w.vec_->shared_episode(0);
            const py::ssize_t M = ep->n_obstacles;
            return view(ep->obstacle.data(), {M, 2}, {4, 4 * M}, ep);
          },
          "(M, 2) float32 view (x, y)")
      .def(
          "graph",
          [](PyWorld& w) {
            py::dict d = w.observations();
            d.attr("pop")("state");
            d.attr("pop")("goal");
            return d;
          },
          "Every agent's incoming edges: edge_index (2, T) [sender, receiver] (sender: agent or "
          "obstacle index by edge_type), edge_type (T,), edge_attr (T, E), edge_offset (N+1,)")
      .def(
          "step",
          [](PyWorld& w, const py::object& actions) {
            w.step(actions);
            py::tuple f = w.flags();
            py::dict info = f[3];
            py::dict out;
            for (auto kv : info) out[kv.first] = kv.second.attr("__getitem__")(0);
            return py::make_tuple(f[0].attr("__getitem__")(0),
                                  bool(f[1].attr("__getitem__")(0).cast<bool>()),
                                  bool(f[2].attr("__getitem__")(0).cast<bool>()), out);
          },
          py::arg("actions"), "actions (N, A) => (rewards (N,), terminated, truncated, info)")
      .def("policy_actions", &PyVectorEnv::policy_actions, py::arg("model") = py::none(),
           py::arg("method") = "cam", py::arg("candidates") = py::none())
      .def("phi", &PyVectorEnv::phi, py::arg("model"), py::arg("actions"),
           py::arg("method") = "cam", "actions (N, K, A) or (K, A) => (N, K)");

  m.def("evaluate", &evaluate, py::arg("scenario") = py::none(), py::kw_only(),
        py::arg("progress") = py::none(),
        "Runs an evaluation (a scenario file and/or its keys as keyword arguments) => the "
        "columns of episodes.csv as numpy arrays; files are written only when out= is given.");
  m.def("sweep", &sweep, py::arg("file"), py::kw_only(), py::arg("out") = py::none(),
        py::arg("threads") = py::none(), py::arg("shard") = 1, py::arg("shards") = 1,
        py::arg("force") = false, py::arg("progress") = py::none(),
        "Runs (or resumes) a sweep file into its directory => the columns of episodes.csv.");
  m.def("read_table", &read_table, py::arg("path"), "A camx CSV file as a dict of columns.");
}
