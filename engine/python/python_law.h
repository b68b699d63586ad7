// A controller written in Python, in the loop where a registered law is: called at
// every update s_k = kΔ with the newest accepted measurement, as the registered
// controllers are (control/controller.h), and also before the first one has arrived
// (measurement None, j = -1), where a registered law gives 0 by (2).
//
//   controller.update(k, t_s, measurement, j) -> u     (measurement: x(s_j), n values)
//   controller.reset(design)                           (optional, before the run)
//
// reset gets the run's own design as twin.Scene.design() gives it (a bench's sweep
// point redesigns it).
// u is a number (m = 1) or m numbers. The law gives no predicted state: samples.csv's
// gain_ columns stay empty for it.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "control/controller.h"
#include "engine/loop/closed_loop.h"
#include "engine/loop/loop_config.h"
#include "engine/python/bindings.h"

namespace twin::python {

// How a Python controller or estimator failed, thrown through the loop: the message
// names k and t; `cause` holds the Python exception (null for a wrong shape or a value
// that is not a number).
class CallFailure : public std::runtime_error {
 public:
  enum class Of { kController, kEstimator };
  CallFailure(Of of, const std::string& what, std::shared_ptr<py::error_already_set> cause)
      : std::runtime_error(what), of(of), cause(std::move(cause)) {}
  Of of;
  std::shared_ptr<py::error_already_set> cause;
};

// Raises twin.ControllerError or twin.EstimatorError from a failure (the cause
// chained); throws py::error_already_set.
[[noreturn]] void RaiseFailure(const CallFailure& f);

// The failure of a Python call that raised `e`: "WHERE raised TYPE: MESSAGE"
CallFailure Raised(CallFailure::Of of, const std::string& where, py::error_already_set& e);

// u from a Python value: a number (m = 1) or m numbers, all finite; else the reason
// in `why` (empty when it is good)
control::Vector InputFrom(const py::handle& value, int m, std::string& why);

// the law factory of RunOptions::law for `controller`, an object (factory false) or a
// callable that makes one for each run (factory true, a bench's)
engine::RunOptions::LawFactory PythonLawFactory(py::handle controller, bool factory, const std::string& file);

class PythonLaw : public control::ControllerLaw {
 public:
  // takes the GIL itself; `file`: the scene's, for the design's "scene"
  PythonLaw(py::handle controller, const engine::LoopConfig& config, const control::Design& design,
            const std::string& file);
  ~PythonLaw() override;
  control::LawOutput Compute(std::int64_t k, int d, const control::Vector& x,
                             const control::InputLog& log) const override;
  control::Vector WithoutMeasurement(std::int64_t k, int m) const override;

 private:
  control::Vector Call(std::int64_t k, const control::Vector* x, std::int64_t j) const;
  py::object update_;
  double period_s_;
  int n_, m_;
};

}  // namespace twin::python
