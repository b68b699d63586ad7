// What the Python module's parts share: the scene as Python holds it, the
// translation of the engine's errors and signals, and each part's Bind function.
//
// The GIL is released while the engine runs; a Python controller, estimator or
// callback takes it back for its call. Ctrl-C stops a run at its next event, as
// SIGINT does `twin run`, and raises KeyboardInterrupt.
#pragma once

#include <pybind11/pybind11.h>

#include <csignal>
#include <memory>
#include <string>

#include "engine/scene/scene.h"

namespace twin::python {

namespace py = pybind11;

using ScenePtr = std::shared_ptr<const engine::Scene>;

// twin.TwinError and the kinds below it, created by BindErrors
struct Errors {
  py::object twin, scene, controller, estimator;
};
const Errors& ModuleErrors();

// While it lives, SIGINT and SIGTERM set the engine's stop flag (engine/core/interrupt.h)
// instead of running Python's handlers, on the main thread only; Raise() then raises
// KeyboardInterrupt when a signal came. The handlers before are restored after.
class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  const std::atomic<bool>* flag() const;
  void RaiseIfStopped() const;

 private:
  bool installed_ = false;
  struct sigaction int_ {}, term_ {};
};

// `controller` names a registered one: its name, else a ValueError
void RequireController(const std::string& name);

void BindErrors(py::module_& m);
void BindScene(py::module_& m);
void BindRun(py::module_& m);
void BindEnv(py::module_& m);
void BindBench(py::module_& m);

}  // namespace twin::python
