// The stepped loop for twin.Env (engine/loop/closed_loop.h: SteppedLoop): the run
// paused before each control update s_k, whose u_k Python gives.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <limits>
#include <opencv2/core/mat.hpp>

#include "engine/loop/stepped_loop.h"
#include "engine/python/columns.h"
#include "engine/python/python_law.h"

namespace twin::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

py::array_t<double> Array(const Eigen::VectorXd& v) { return py::array_t<double>(v.size(), v.data()); }

class Stepper {
 public:
  Stepper(ScenePtr scene, bool images) : scene_(std::move(scene)) {
    engine::RunOptions options;
    if (images) options.frame_sink = [this](const engine::FrameView& f) { f.image->copyTo(frame_); };
    py::gil_scoped_release free;
    loop_ = std::make_unique<engine::SteppedLoop>(*scene_, std::move(options));
  }
  bool Advance() {
    py::gil_scoped_release free;
    return loop_->Advance();
  }
  // (j, x(s_j)) of the newest accepted measurement, or None
  py::object Measurement() const {
    const control::Measurement* m = loop_->measurement();
    if (!m) return py::none();
    return py::make_tuple(m->k, Array(m->x));
  }
  // the last frame the camera formed (mono8, rows × columns), or None
  py::object Frame() const {
    if (frame_.empty()) return py::none();
    return py::array_t<std::uint8_t>({frame_.rows, frame_.cols}, frame_.data);
  }
  // u_k at the paused update, then on to the next one: (alive, k, t_s, j, x(s_j) or
  // None, x_true, d, τsc(k), τca(k)) in one call, as Env.step needs them; NaN for a
  // delay not known yet or lost
  py::tuple StepAndAdvance(const py::handle& action) {
    if (loop_->k() < 0) throw py::value_error("the run has ended: reset() starts another");
    std::string why;
    const control::Vector u = InputFrom(action, static_cast<int>(scene_->design.plant.B.cols()), why);
    if (!why.empty()) throw py::value_error("the action " + why);
    engine::SampleRecord made;
    bool alive = false;
    {
      py::gil_scoped_release free;
      made = loop_->Step(u);
      alive = loop_->Advance();
    }
    const control::Measurement* m = loop_->measurement();
    return py::make_tuple(alive, loop_->k(), loop_->t_s(), m ? m->k : -1, m ? py::object(Array(m->x)) : py::none(),
                          Array(loop_->true_state()), made.d, made.tau_sc_s >= 0 ? made.tau_sc_s : kNaN,
                          made.tau_ca_s >= 0 ? made.tau_ca_s : kNaN);
  }
  py::dict Finish(const std::string& controller) {
    engine::RunResult r;
    {
      py::gil_scoped_release free;
      r = loop_->Finish();
    }
    return RunResultDict(*scene_, r, controller);
  }
  const engine::SteppedLoop& loop() const { return *loop_; }

 private:
  ScenePtr scene_;
  cv::Mat frame_;
  std::unique_ptr<engine::SteppedLoop> loop_;
};

}  // namespace

void BindEnv(py::module_& m) {
  py::class_<Stepper>(m, "SteppedLoop", "The closed loop paused before each control update (twin.Env).")
      .def(py::init<ScenePtr, bool>(), py::arg("scene"), py::arg("images") = false)
      .def("advance", &Stepper::Advance, "run to the next control update; False when the run has ended")
      .def_property_readonly(
          "k", [](const Stepper& s) { return s.loop().k(); }, "the paused update's k (-1 when none is)")
      .def_property_readonly(
          "t_s", [](const Stepper& s) { return s.loop().t_s(); }, "the time, s")
      .def(
          "true_state", [](const Stepper& s) { return Array(s.loop().true_state()); }, "the plant's state now")
      .def("measurement", &Stepper::Measurement, "(j, x(s_j)), the newest accepted measurement, or None")
      .def("frame", &Stepper::Frame, "the last frame the camera formed (uint8, 494 × 659), or None")
      .def("step_and_advance", &Stepper::StepAndAdvance, py::arg("u"),
           "apply u_k and advance(): (alive, k, t_s, j, x(s_j) or None, x_true, d, tau_sc_s, tau_ca_s)")
      .def("finish", &Stepper::Finish, py::arg("controller") = "env",
           "the run's result, as twin.run's: {samples, summary, warnings, status}");
}

}  // namespace twin::python
