// The `camx` Python module (pybind11): models, worlds, a vector env and runs over the engine.
// Bindings only: every number comes from core/, envs/ and the run library, as the command line's
// do; arrays cross as numpy (float32 for states, actions and features).
#include "core/io/shipped.h"
#include "python/common.h"

PYBIND11_MODULE(camx, m) {
  m.doc() =
      "camx: Control Admissibility Models for multi-agent navigation (the engine from Python)";
  m.attr("__version__") = CAMX_VERSION;
  m.def(
      "shipped_file", [](const std::string& path) { return camx::shipped_file(path); },
      py::arg("path"),
      "The path of a file camx ships, named by its path in the source tree (e.g. "
      "'scenarios/eval/car.yaml', 'scenarios/models/car.safetensors'): the working directory's "
      "copy, else the installed camx's (PREFIX/share/camx), else the source tree's.");
  camx::python::bind_worlds(m);
  camx::python::bind_models(m);
  camx::python::bind_runs(m);
}
