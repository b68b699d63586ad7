#include "engine/python/python_law.h"

#include <pybind11/numpy.h>

#include <cmath>
#include <sstream>

#include "engine/outputs/design_report.h"

namespace twin::python {

void RaiseFailure(const CallFailure& f) {
  PyObject* type = f.of == CallFailure::Of::kController ? ModuleErrors().controller.ptr() : ModuleErrors().estimator.ptr();
  if (f.cause) {
    py::raise_from(*f.cause, type, f.what());
  } else {
    PyErr_SetString(type, f.what());
  }
  throw py::error_already_set();
}

CallFailure Raised(CallFailure::Of of, const std::string& where, py::error_already_set& e) {
  const std::string text =
      where + " raised " + std::string(py::str(e.type().attr("__name__"))) + ": " + std::string(py::str(e.value()));
  return CallFailure(of, text, std::make_shared<py::error_already_set>(std::move(e)));
}

control::Vector InputFrom(const py::handle& value, int m, std::string& why) {
  control::Vector u;
  if (value.is_none()) {
    why = "returned None";
    return u;
  }
  const py::array_t<double, py::array::forcecast> a = py::array_t<double, py::array::forcecast>::ensure(value);
  if (!a) {
    PyErr_Clear();
    why = "returned " + std::string(py::str(py::type::handle_of(value).attr("__name__"))) + ", not numbers";
    return u;
  }
  if (a.ndim() > 1 || a.size() != m) {
    std::ostringstream s;
    s << "returned " << a.size() << " value" << (a.size() == 1 ? "" : "s") << " of " << a.ndim()
      << " dimension(s); the input has " << m;
    why = s.str();
    return u;
  }
  u = Eigen::Map<const control::Vector>(a.data(), m);
  if (!u.allFinite()) why = "returned a value that is not a finite number";
  return u;
}

PythonLaw::PythonLaw(py::handle controller, const engine::LoopConfig& config, const control::Design& design,
                     const std::string& file)
    : period_s_(config.design.sampling.period_s),
      n_(static_cast<int>(config.design.plant.A.rows())),
      m_(static_cast<int>(design.ext.m)) {
  py::gil_scoped_acquire gil;
  update_ = controller.attr("update");
  if (!py::hasattr(controller, "reset")) return;
  try {
    const std::string text = engine::DesignToJson(config.design, design, file).dump();
    controller.attr("reset")(py::module_::import("twin.scene").attr("design_arrays")(text));
  } catch (py::error_already_set& e) {
    throw Raised(CallFailure::Of::kController, "the controller's reset", e);
  }
}

engine::RunOptions::LawFactory PythonLawFactory(py::handle controller, bool factory, const std::string& file) {
  return [controller, factory, file](const engine::LoopConfig& config, const control::Design& design) {
    py::gil_scoped_acquire gil;
    if (!factory) return std::make_unique<PythonLaw>(controller, config, design, file);
    py::object made;
    try {
      made = controller();
    } catch (py::error_already_set& e) {
      throw Raised(CallFailure::Of::kController, "the controller's factory", e);
    }
    if (!py::hasattr(made, "update"))
      throw CallFailure(CallFailure::Of::kController, "the controller's factory made an object without update()",
                        nullptr);
    return std::make_unique<PythonLaw>(made, config, design, file);
  };
}

PythonLaw::~PythonLaw() {
  py::gil_scoped_acquire gil;
  update_ = py::object();
}

control::LawOutput PythonLaw::Compute(std::int64_t k, int d, const control::Vector& x,
                                      const control::InputLog&) const {
  return {Call(k, &x, k - 1 - d), control::Vector()};
}

control::Vector PythonLaw::WithoutMeasurement(std::int64_t k, int) const { return Call(k, nullptr, -1); }

control::Vector PythonLaw::Call(std::int64_t k, const control::Vector* x, std::int64_t j) const {
  const double t_s = static_cast<double>(k) * period_s_;
  std::ostringstream at;
  auto where = [&] {
    at << "the controller's update at k = " << k << ", t = " << t_s << " s";
    return at.str();
  };
  py::gil_scoped_acquire gil;
  control::Vector u;
  std::string why;
  try {
    py::object measurement = x ? py::object(py::array_t<double>(x->size(), x->data())) : py::object(py::none());
    const py::object value = update_(k, t_s, measurement, j);
    u = InputFrom(value, m_, why);
  } catch (py::error_already_set& e) {
    throw Raised(CallFailure::Of::kController, where(), e);
  }
  if (!why.empty()) throw CallFailure(CallFailure::Of::kController, where() + " " + why, nullptr);
  return u;
}

}  // namespace twin::python
