// The `camx` Python module (pybind11): models, worlds, a vector env and runs over the engine.
// Bindings only: every number comes from core/, envs/ and the run library, as the command line's
// do; arrays cross as numpy (float32 for states, actions and features).
#include "python/common.h"

PYBIND11_MODULE(camx, m) {
  m.doc() =
      "camx: Control Admissibility Models for multi-agent navigation (the engine from Python)";
  m.attr("__version__") = CAMX_VERSION;
  camx::python::bind_worlds(m);
  camx::python::bind_models(m);
  camx::python::bind_runs(m);
}
