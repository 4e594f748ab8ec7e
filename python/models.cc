// The `camx` Python module: models (load_model, save_model, Model and its phi).
#include "python/models.h"

#include "python/common.h"

namespace camx::python {

namespace {

// ---- models ----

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
    const SingleWorld* w = find_single_world(env);
    if (!w)
      raise_message("env '" + env + "': an MLP CAM (keys net.*) is for a single-agent world (" +
                    world_names_text() + ")");
    if (in <= w->feature_dim)
      raise_message("parameters['net.0.weight'] has " + std::to_string(in) +
                    " columns; expected the world's " + std::to_string(w->feature_dim) +
                    " features + action_dim");
    f.metadata["kind"] = "mlp";
    f.metadata["input_dim"] = std::to_string(w->feature_dim);
    f.metadata["action_dim"] = std::to_string(in - w->feature_dim);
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

}  // namespace

void bind_models(py::module_& m) {
  py::class_<Model>(m, "Model", "A CAM (graph network) or MLP CAM loaded from a .safetensors file.")
      .def_property_readonly("kind", [](const Model& x) { return x.cam ? "cam" : "mlp"; },
                             "'cam' (a graph network) or 'mlp' (a single-agent world's MLP CAM)")
      .def_property_readonly("path", [](const Model& x) { return x.path; },
                             "the file it was loaded from ('' for a model made in memory)")
      .def_property_readonly("env", [](const Model& x) { return x.cam ? x.cam->env : x.mlp->env; },
                             "the world it was trained for")
      .def_property_readonly(
          "threshold", [](const Model& x) { return x.cam ? x.cam->threshold : x.mlp->threshold; },
          "its admissibility threshold: an action is admissible when phi > threshold")
      .def_property_readonly(
          "setting_thresholds",
          [](const Model& x) {
            return x.cam ? x.cam->setting_threshold : std::map<std::string, float>{};
          },
          "the settings with a threshold of their own (from `camx calibrate --per-task`), as a "
          "dict setting -> threshold; the others use `threshold`")
      .def(
          "threshold_in",
          [](const Model& x, const std::string& setting) {
            return x.cam ? x.cam->threshold_in(setting) : x.mlp->threshold;
          },
          py::arg("setting"),
          "The threshold a run in `setting` uses: the setting's own when the file has one, else "
          "`threshold`.")
      .def_property_readonly(
          "hidden", [](const Model& x) { return x.cam ? x.cam->hidden : x.mlp->p.hidden; },
          "hidden width H")
      .def_property_readonly(
          "layers", [](const Model& x) { return x.cam ? x.cam->layers : 2; },
          "message-passing layers K (an MLP CAM: its hidden layers, 2)")
      .def_property_readonly(
          "edge_dim", [](const Model& x) { return x.cam ? x.cam->edge_dim : 0; },
          "floats per edge of the graphs it scores (0 for an MLP CAM)")
      .def_property_readonly(
          "input_dim", [](const Model& x) { return x.mlp ? x.mlp->p.input_dim : 0; },
          "an MLP CAM's state features (0 for a graph network)")
      .def_property_readonly(
          "action_dim",
          [](const Model& x) { return x.cam ? x.cam->action_dim : x.mlp->p.action_dim; },
          "floats per action")
      .def_property_readonly(
          "metadata", [](const Model& x) { return x.metadata(); },
          "the file's metadata (env, sizes, threshold, training provenance) as a dict of str")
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
}

}  // namespace camx::python
