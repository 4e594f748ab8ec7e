// Helpers every file of the `camx` Python module shares: the command line's errors as Python
// exceptions, numpy arrays in and out, keyword arguments as a scenario file's keys, and long
// calls run with the GIL released.
#pragma once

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
#include "core/engine/engine.h"
#include "core/engine/vector_env.h"
#include "core/io/input_file.h"
#include "core/io/safetensors.h"
#include "core/io/scenario.h"
#include "core/nn/cam_forward.h"
#include "core/nn/mlp_cam.h"
#include "core/policy/method.h"
#include "envs/registry.h"

namespace py = pybind11;

namespace camx::python {

using run::RunStatus;

// ---- errors: the command line's messages as Python exceptions ----

[[noreturn]] inline void raise_message(const std::string& message, PyObject* kind = nullptr) {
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
inline uint64_t seed_arg(const py::object& o) {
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

inline void check_or_raise(const Status& st) {
  if (!st) raise_message(st.error().message);
}

inline void raise_run(const RunStatus& st) {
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

inline std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// the array has exactly these dimensions (-1: any), else ValueError naming it
inline void expect_shape(const py::array& a, const std::string& name,
                         std::vector<py::ssize_t> want) {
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
inline void check_values(const float* v, size_t n, const std::string& name, bool unit_box) {
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i]) || (unit_box && (v[i] < -1.0f || v[i] > 1.0f))) {
      raise_message(name + ": element " + std::to_string(i) + " (flat index) is " +
                    std::to_string(v[i]) + "; expected " +
                    (unit_box ? "a finite number in [-1, 1]" : "a finite number"));
    }
  }
}

// ---- keyword arguments as a scenario file's keys ----

inline std::string path_or_str(const py::handle& v, const std::string& key) {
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
inline EvalOptions eval_options(const py::kwargs& kwargs, const std::string& call) {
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
inline RunStatus run_long(const std::function<RunStatus(const run::RunHooks&)>& body,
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

inline void emit_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1);
}

// the module's parts, each binding its names into m
void bind_models(py::module_& m);
void bind_worlds(py::module_& m);
void bind_runs(py::module_& m);

// The lock of a mutable object (VectorEnv, World) for one call from Python: a call on an
// object another thread is in waits for it, and calls on other objects run in parallel. It is
// taken with the GIL released (the thread inside may need the GIL back to finish) and held to
// the call's end; recursive, so a call made of the object's other calls holds it once.
class ObjectLock {
 public:
  explicit ObjectLock(std::recursive_mutex& m) : lock_(m, std::defer_lock) {
    if (lock_.try_lock()) return;
    py::gil_scoped_release release;
    lock_.lock();
  }

 private:
  std::unique_lock<std::recursive_mutex> lock_;
};

}  // namespace camx::python
