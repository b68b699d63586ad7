// Estimators from Python (estimator_bindings.cpp).
#pragma once

#include "engine/python/bindings.h"
#include "vision/estimate/estimator.h"

namespace twin::python {

// `estimator(image, info) -> (alpha_m, theta_rad) or None` as the loop's estimator; it
// throws CallFailure (python_law.h) when the call raises or returns something else
vision::ExternalEstimator PythonEstimator(py::handle estimator, double period_s);
// twin._twin.Estimator: the built-in OpenCV estimator, configured as a scene's
void BindEstimator(py::module_& m);

}  // namespace twin::python
