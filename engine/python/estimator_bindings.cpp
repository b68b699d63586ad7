// Estimators from Python: a Python callable in the OpenCV estimator's place
// (vision::ExternalEstimator), and the built-in OpenCV estimator for Python to call.
//
//   estimator(image, info) -> (alpha_m, theta_rad) or None
//
// image: the frame, uint8 rows × columns (a copy); info: {"k", "t_s"} of its trigger
// s_k. Its wall time, with the call's, is the compute time a `measured` mode reads.
#include <pybind11/numpy.h>

#include <cmath>
#include <opencv2/core/mat.hpp>
#include <sstream>

#include "engine/python/estimators.h"
#include "engine/python/python_law.h"

namespace twin::python {
namespace {

// (α, θ) from a Python value, or the reason it is not
std::optional<vision::Detection> DetectionFrom(const py::handle& value, std::string& why) {
  if (value.is_none()) return std::nullopt;
  std::string input_why;
  const control::Vector v = InputFrom(value, 2, input_why);
  if (!input_why.empty()) {
    why = input_why.find("not a finite") != std::string::npos ? input_why : "did not return (alpha_m, theta_rad) or None";
    return std::nullopt;
  }
  vision::Detection d;
  d.alpha_m = v(0);
  d.theta_rad = v(1);
  return d;
}

class Estimator {
 public:
  explicit Estimator(const ScenePtr& scene)
      : scene_(scene),
        estimator_(scene->vision.EstimatorCalibration(scene->camera), scene->vision.geometry,
                   scene->vision.estimator) {}
  py::object Estimate(const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& image) {
    if (image.ndim() != 2 || image.shape(0) != vision::CameraConfig::kHeightPx || image.shape(1) != vision::CameraConfig::kWidthPx) {
      std::ostringstream s;
      s << "the image must be " << vision::CameraConfig::kHeightPx << " × " << vision::CameraConfig::kWidthPx << " (rows × columns)";
      throw py::value_error(s.str());
    }
    const cv::Mat frame(static_cast<int>(image.shape(0)), static_cast<int>(image.shape(1)), CV_8UC1,
                        const_cast<std::uint8_t*>(image.data()));
    std::optional<vision::Detection> d;
    {
      py::gil_scoped_release free;
      d = estimator_.Estimate(frame);
    }
    if (!d) return py::none();
    return py::make_tuple(d->alpha_m, d->theta_rad);
  }
  void Reset() { estimator_.Reset(); }

 private:
  ScenePtr scene_;
  vision::Estimator estimator_;
};

}  // namespace

py::array_t<std::uint8_t> Image(const cv::Mat& frame) {
  py::array_t<std::uint8_t> a({frame.rows, frame.cols});
  for (int r = 0; r < frame.rows; ++r) std::copy_n(frame.ptr<std::uint8_t>(r), frame.cols, a.mutable_data(r, 0));
  return a;
}

py::dict FrameInfo(const engine::FrameView& f) {
  py::dict info;
  info["k"] = f.k;
  info["t_s"] = f.t_s;
  info["alpha_m"] = f.true_pose.cart_position_m;
  info["theta_rad"] = f.true_pose.pendulum_angle_rad;
  info["mid_alpha_m"] = f.mid_exposure_pose.cart_position_m;
  info["mid_theta_rad"] = f.mid_exposure_pose.pendulum_angle_rad;
  const std::optional<vision::Detection>& d = *f.detection;
  info["detection"] = d ? py::object(py::make_tuple(d->alpha_m, d->theta_rad)) : py::object(py::none());
  if (f.y12) {
    py::array_t<std::uint16_t> y12({f.y12->rows, f.y12->cols});
    for (int r = 0; r < f.y12->rows; ++r)
      std::copy_n(f.y12->ptr<std::uint16_t>(r), f.y12->cols, y12.mutable_data(r, 0));
    info["y12"] = y12;
  }
  return info;
}

vision::ExternalEstimator PythonEstimator(py::handle estimator, double period_s) {
  return [estimator, period_s](const cv::Mat& frame, double t_s) {
    const auto k = static_cast<std::int64_t>(std::llround(t_s / period_s));
    std::ostringstream at;
    at << "the estimator at k = " << k << ", t = " << t_s << " s";
    py::gil_scoped_acquire gil;
    std::optional<vision::Detection> d;
    std::string why;
    try {
      py::dict info;
      info["k"] = k;
      info["t_s"] = t_s;
      d = DetectionFrom(estimator(Image(frame), info), why);
    } catch (py::error_already_set& e) {
      throw Raised(CallFailure::Of::kEstimator, at.str(), e);
    }
    if (!why.empty()) throw CallFailure(CallFailure::Of::kEstimator, at.str() + " " + why, nullptr);
    return d;
  };
}

void BindEstimator(py::module_& m) {
  py::class_<Estimator>(m, "Estimator", "The twin's OpenCV edge/Hough estimator, configured as the scene's.")
      .def(py::init<ScenePtr>(), py::arg("scene"))
      .def("estimate", &Estimator::Estimate, py::arg("image"),
           "(alpha_m, theta_rad) from a mono8 frame, or None when the cart or the rod is not found")
      .def("reset", &Estimator::Reset, "forget the last angle (it narrows the next frame's search)");
}

}  // namespace twin::python
