// The `camx` Python module: worlds and the vector env (World, VectorEnv, envs, env_spec).
#include "python/common.h"
#include "python/models.h"

namespace camx::python {

namespace {

// ---- worlds and the vector env ----

// an env's scenes as an evaluation plans them: the keys checked with the command line's
// messages (method greedy: no model is read)
struct Scenes {
  run::EvalPlan plan;  // of a swarm env (plan_scenes refuses the others)
  const run::SwarmEval& swarm() const { return *plan.swarm(); }
  const Env& env() const { return *swarm().env; }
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
  if (!s.plan.swarm())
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
    const EvalConfig& cfg = scenes_->swarm().config;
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
  // this object's lock for one call from Python (every call that reads or changes its state)
  ObjectLock guard() const { return ObjectLock(mutex_); }

  void reset(uint64_t seed) {
    const ObjectLock lock = guard();
    Status st = Ok{};
    {
      py::gil_scoped_release release;
      st = vec_->reset(seed);
    }
    check_or_raise(st);
  }

  void step(const py::object& actions_obj) {
    const ObjectLock lock = guard();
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
    const ObjectLock lock = guard();
    if (!vec_->started()) raise_message("policy_actions() before reset()");
    const Method& m = method_of(method, spec(), N(), false);
    PolicyConfig pc = scenes_->swarm().config.policy;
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
    const ObjectLock lock = guard();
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
      vec_->phi(*cam, m, scenes_->swarm().config.policy.limits, ap, static_cast<int>(K), o);
    }
    return out;
  }

  // the obstacles of every slot's episode, batched: (M, 2) and offsets (B + 1)
  py::tuple obstacles() {
    const ObjectLock lock = guard();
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
    const ObjectLock lock = guard();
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
    const ObjectLock lock = guard();
    Flags f(B(), N());
    for (int b = 0; b < B(); ++b) write_flags(b, f);
    return f.tuple();
  }

  // steps n times with the same actions, nothing returned to Python: the engine's own stepping
  // for the benchmark of the bindings' cost; seconds taken
  double step_native(const py::object& actions_obj, int n) {
    const ObjectLock lock = guard();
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
  mutable std::recursive_mutex mutex_;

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

namespace {

// VectorEnv: B episodes stepped together
void bind_vector_env(py::module_& m) {
  py::class_<PyVectorEnv>(m, "VectorEnv",
                          "num_envs episodes of one swarm env, stepped in parallel "
                          "(Gymnasium-style vector API; next-step autoreset).")
      .def(py::init([](const std::string& env, int num_envs, const py::kwargs& kw) {
             return std::make_unique<PyVectorEnv>(env, num_envs, true, kw, "VectorEnv");
           }),
           py::arg("env"), py::arg("num_envs"))
      .def_property_readonly("num_envs", &PyVectorEnv::B, "episodes stepped together, B")
      .def_property_readonly("num_agents", &PyVectorEnv::N, "agents of every episode, N")
      .def_property_readonly(
          "spec", [](const PyVectorEnv& v) { return spec_dict(v.spec()); },
          "the env's dimensions and names, as camx.env_spec(env) gives them")
      .def(
          "reset",
          [](PyVectorEnv& v, const py::object& seed) {
            const ObjectLock lock = v.guard();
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
            const ObjectLock lock = v.guard();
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
}

// World's read-only views of its live episode: state, goals, obstacles
void bind_world_views(py::class_<PyWorld>& world) {
  world
      .def_property_readonly(
          "state",
          [](const PyWorld& w) {
            const ObjectLock lock = w.guard();
            auto ep = w.vec_->shared_episode(0);
            const py::ssize_t N = ep->n_agents, S = ep->state_dim;
            return view(ep->state.data(), {N, S}, {4, 4 * N}, ep);
          },
          "(N, S) float32, a read-only view of the live state")
      .def_property_readonly(
          "goal",
          [](const PyWorld& w) {
            const ObjectLock lock = w.guard();
            auto ep = w.vec_->shared_episode(0);
            const py::ssize_t N = ep->n_agents, P = ep->pos_dim;
            return view(ep->goal.data(), {N, P}, {4, 4 * N}, ep);
          },
          "(N, P) float32 view")
      .def_property_readonly(
          "obstacles",
          [](const PyWorld& w) {
            const ObjectLock lock = w.guard();
            auto ep = w.vec_->shared_episode(0);
            const py::ssize_t M = ep->n_obstacles;
            return view(ep->obstacle.data(), {M, 2}, {4, 4 * M}, ep);
          },
          "(M, 2) float32 view (x, y)");
}

// World: one episode, its arrays without the batch dimension
void bind_world(py::module_& m) {
  py::class_<PyWorld> world(m, "World",
                            "One episode of a swarm env; state, goals and obstacles as views.");
  bind_world_views(world);
  world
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
      .def_property_readonly(
          "spec", [](const PyWorld& v) { return spec_dict(v.spec()); },
          "the env's dimensions and names, as camx.env_spec(env) gives them")
      .def_property_readonly("num_agents", &PyVectorEnv::N, "agents of the scene, N")
      .def_property_readonly(
          "case_seed",
          [](const PyWorld& w) {
            const ObjectLock lock = w.guard();
            return w.vec_->case_seed(0);
          },
          "the case seed the scene was drawn from")
      .def_property_readonly(
          "steps",
          [](const PyWorld& w) {
            const ObjectLock lock = w.guard();
            return w.vec_->steps(0);
          },
          "steps taken since the scene was drawn")
      .def_property_readonly(
          "map_size",
          [](const PyWorld& w) {
            const ObjectLock lock = w.guard();
            return w.vec_->episode(0).map_size;
          },
          "the side of the square map")
      .def(
          "graph",
          [](PyWorld& w) {
            const ObjectLock lock = w.guard();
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
            const ObjectLock lock = w.guard();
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
           py::arg("method") = "cam", py::arg("candidates") = py::none(),
           "The engine's action choice at the current state (N, A), as camx eval makes it.")
      .def("phi", &PyVectorEnv::phi, py::arg("model"), py::arg("actions"),
           py::arg("method") = "cam", "actions (N, K, A) or (K, A) => (N, K)");
}

}  // namespace

void bind_worlds(py::module_& m) {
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
  bind_vector_env(m);
  bind_world(m);
}

}  // namespace camx::python
