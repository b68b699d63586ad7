// twin._twin: the extension module under the `twin` package (twin/__init__.py).
#include <opencv2/core/utility.hpp>

#include "control/controller.h"
#include "engine/core/interrupt.h"
#include "engine/python/bindings.h"
#include "engine/python/estimators.h"

namespace twin::python {

const Errors& ModuleErrors() {
  // created once by BindErrors, for the life of the interpreter
  static Errors* errors = new Errors;
  return *errors;
}

void BindErrors(py::module_& m) {
  Errors& e = const_cast<Errors&>(ModuleErrors());
  e.twin = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "twin.TwinError", "A problem a user can act on: a bad scene, option, file or parameter.", PyExc_Exception,
      nullptr));
  auto kind = [&](const char* name, const char* doc) {
    return py::reinterpret_steal<py::object>(
        PyErr_NewExceptionWithDoc((std::string("twin.") + name).c_str(), doc, e.twin.ptr(), nullptr));
  };
  e.scene = kind("SceneError", "A scene that does not load: the message names file:line:col and the key path.");
  e.controller = kind("ControllerError",
                      "A Python controller raised, or returned an input of the wrong shape or not a number.\n"
                      "The message names k and t; the cause is the Python exception.");
  e.estimator = kind("EstimatorError",
                     "A Python estimator raised, or returned neither (alpha_m, theta_rad) nor None.\n"
                     "The message names k and t; the cause is the Python exception.");
  m.attr("TwinError") = e.twin;
  m.attr("SceneError") = e.scene;
  m.attr("ControllerError") = e.controller;
  m.attr("EstimatorError") = e.estimator;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const engine::SceneError& x) {
      PyErr_SetString(ModuleErrors().scene.ptr(), x.what());
    } catch (const core::UserError& x) {
      PyErr_SetString(ModuleErrors().twin.ptr(), x.what());
    }
  });
}

StopOnSignal::StopOnSignal() {
  const py::object threading = py::module_::import("threading");
  if (!threading.attr("current_thread")().is(threading.attr("main_thread")())) return;
  sigaction(SIGINT, nullptr, &int_);
  sigaction(SIGTERM, nullptr, &term_);
  core::StopFlag().store(false);
  core::InstallStopHandlers();
  installed_ = true;
}

StopOnSignal::~StopOnSignal() {
  if (!installed_) return;
  sigaction(SIGINT, &int_, nullptr);
  sigaction(SIGTERM, &term_, nullptr);
}

const std::atomic<bool>* StopOnSignal::flag() const { return installed_ ? &core::StopFlag() : nullptr; }

void StopOnSignal::RaiseIfStopped() const {
  if (!installed_ || !core::StopFlag().exchange(false)) return;
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw py::error_already_set();
}

void RequireController(const std::string& name) {
  if (!control::FindController(name))
    throw py::value_error("unknown controller '" + name + "'; known: " + control::ControllerNames());
}

}  // namespace twin::python

PYBIND11_MODULE(_twin, m) {
  using namespace twin::python;
  m.doc() = "The twin's engine: scenes, runs, the stepped loop and bench jobs (see the twin package).";
  // as the command line does: the twin shares the CPUs out itself
  cv::setNumThreads(1);
  m.attr("__version__") = TWIN_VERSION;
  BindErrors(m);
  BindScene(m);
  BindRun(m);
  BindEnv(m);
  BindBench(m);
  BindEstimator(m);
}
