// Estimators and frames from Python (estimator_bindings.cpp).
#pragma once

#include <pybind11/numpy.h>

#include "engine/loop/closed_loop.h"
#include "engine/python/bindings.h"
#include "vision/estimate/estimator.h"

namespace twin::python {

// `estimator(image, info) -> (alpha_m, theta_rad) or None` as the loop's estimator; it
// throws CallFailure (python_law.h) when the call raises or returns something else
vision::ExternalEstimator PythonEstimator(py::handle estimator, double period_s);
// a frame as a numpy array (uint8, rows × columns, a copy)
py::array_t<std::uint8_t> Image(const cv::Mat& frame);
// a frame's truth: k, t_s, alpha_m and theta_rad at the trigger, mid_alpha_m and
// mid_theta_rad at mid-exposure, detection (alpha_m, theta_rad) or None, and y12 (the
// sensor's 12-bit codes, uint16) where the run keeps them
py::dict FrameInfo(const engine::FrameView& f);

// twin._twin.Estimator: the built-in OpenCV estimator, configured as a scene's
void BindEstimator(py::module_& m);

}  // namespace twin::python
