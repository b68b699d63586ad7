// Runs from Python: the closed loop of engine/loop/closed_loop.h with a registered or a
// Python controller (python_law.h), its samples as numpy columns named and valued as
// samples.csv's (engine/outputs/run_files.h; an empty field is NaN there), its
// summary as summary.json's text, and optionally a video.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "engine/outputs/run_files.h"
#include "engine/outputs/video_writer.h"
#include "engine/python/columns.h"
#include "engine/python/estimators.h"
#include "engine/python/python_law.h"

namespace twin::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Column {
  std::string name;
  char kind = 'f';  // f: float64, i: int64, b: bool
  std::vector<double> f;
  std::vector<std::int64_t> i;
  std::vector<bool> b;
};

void AddVector(std::vector<Column>& c, size_t& at, const Eigen::VectorXd& v, Eigen::Index size) {
  for (Eigen::Index i = 0; i < size; ++i) c[at++].f.push_back(v.size() == size ? v(i) : kNaN);
}

}  // namespace

py::dict SampleColumns(const engine::Scene& scene, const std::vector<engine::SampleRecord>& samples) {
  const std::vector<std::string> names = engine::SamplesCsvColumns(scene);
  const Eigen::Index n = scene.design.plant.A.rows(), m = scene.design.plant.B.cols();
  std::vector<Column> c(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    c[i].name = names[i];
    if (names[i] == "k" || names[i] == "used_k" || names[i] == "d") c[i].kind = 'i';
    if (i + 6 >= names.size()) c[i].kind = 'b';  // the six flags
  }
  for (const engine::SampleRecord& s : samples) {
    size_t at = 0;
    c[at++].i.push_back(s.k);
    c[at++].f.push_back(s.t_s);
    for (const Eigen::VectorXd* v : {&s.x_true, &s.x_measured, &s.x_used, &s.x_gain}) AddVector(c, at, *v, n);
    c[at++].i.push_back(s.used_k);
    AddVector(c, at, s.u, m);
    c[at++].i.push_back(s.d);
    c[at++].f.push_back(s.processing_s);
    c[at++].f.push_back(s.tau_sc_s >= 0 ? s.tau_sc_s : kNaN);
    c[at++].f.push_back(s.tau_ca_s >= 0 ? s.tau_ca_s : kNaN);
    for (bool flag : {s.detected, s.sc_lost, s.sc_rejected, s.ca_lost, s.ca_rejected, s.beyond_N1})
      c[at++].b.push_back(flag);
  }
  py::dict out;
  for (const Column& col : c) {
    const auto rows = static_cast<py::ssize_t>(samples.size());
    if (col.kind == 'f') {
      out[col.name.c_str()] = py::array_t<double>(rows, col.f.data());
    } else if (col.kind == 'i') {
      out[col.name.c_str()] = py::array_t<std::int64_t>(rows, col.i.data());
    } else {
      py::array_t<bool> a(rows);
      for (py::ssize_t r = 0; r < rows; ++r) a.mutable_at(r) = col.b[static_cast<size_t>(r)];
      out[col.name.c_str()] = a;
    }
  }
  return out;
}

py::dict SampleRow(const engine::Scene& scene, const engine::SampleRecord& s) {
  const py::dict columns = SampleColumns(scene, {s});
  py::dict row;
  for (const auto& item : columns) row[item.first] = item.second.attr("__getitem__")(0).attr("item")();
  return row;
}

py::dict RunResultDict(const engine::Scene& scene, const engine::RunResult& r, const std::string& controller) {
  py::dict out;
  out["samples"] = SampleColumns(scene, r.samples);
  out["summary"] = engine::SummaryJson(scene, r, controller);
  out["warnings"] = r.warnings;
  out["status"] = engine::ToString(r.status);
  return out;
}

namespace {

struct VideoArgs {
  std::string path;
  bool panel = false;
  double speed = 1.0;
};

std::unique_ptr<engine::VideoWriter> MakeVideo(const engine::Scene& scene, const VideoArgs& args,
                                               const std::string& controller, engine::RunOptions& options) {
  if (args.path.empty()) return nullptr;
  if (!scene.cart_pendulum()) throw core::UserError("a video needs the cart-pendulum plant");
  engine::CheckVideoPath(args.path, "");
  engine::VideoOptions video;
  video.path = args.path;
  video.side_panel = args.panel;
  video.speed = args.speed;
  video.label = controller + "  seed " + std::to_string(scene.simulation.seed);
  video.duration_s = scene.simulation.duration_s;
  auto writer = std::make_unique<engine::VideoWriter>(video, scene.design.sampling.period_s);
  options.frame_sink = [w = writer.get()](const engine::FrameView& f) { w->Add(f); };
  return writer;
}

py::dict Run(const ScenePtr& scene, const py::object& controller, const py::object& estimator,
             const py::object& on_sample, const py::object& frames, bool frames_y12, const VideoArgs& video) {
  engine::RunOptions options;
  if (!estimator.is_none()) {
    if (!scene->vision_sensing()) throw py::value_error("an estimator needs the camera in the loop (sensing.source: vision)");
    if (!PyCallable_Check(estimator.ptr())) throw py::type_error("an estimator is a callable (image, info) -> (alpha_m, theta_rad) or None");
    options.estimator = PythonEstimator(estimator, scene->design.sampling.period_s);
  }
  std::string name;
  if (py::isinstance<py::str>(controller)) {
    name = controller.cast<std::string>();
    RequireController(name);
    options.controller = name;
  } else {
    if (!py::hasattr(controller, "update"))
      throw py::type_error("a controller is a registered name or an object with update(k, t_s, measurement, j)");
    name = py::hasattr(controller, "name") ? py::str(controller.attr("name")).cast<std::string>()
                                           : py::str(py::type::handle_of(controller).attr("__name__")).cast<std::string>();
    // the object outlives the run: a handle, which takes no reference
    options.law = PythonLawFactory(controller, false, scene->file);
  }
  if (!on_sample.is_none()) {
    options.sample_sink = [&scene, &on_sample](const engine::SampleRecord& s) {
      py::gil_scoped_acquire gil;
      on_sample(SampleRow(*scene, s));
    };
  }
  std::unique_ptr<engine::VideoWriter> writer = MakeVideo(*scene, video, name, options);
  if (!frames.is_none()) {
    if (!scene->cart_pendulum()) throw core::UserError("frames need the cart-pendulum plant (the camera's bench)");
    options.frames_y12 = frames_y12;
    options.frame_sink = [video_sink = options.frame_sink, frames = py::handle(frames)](const engine::FrameView& f) {
      if (video_sink) video_sink(f);
      py::gil_scoped_acquire gil;
      frames(Image(*f.image), FrameInfo(f));
    };
  }
  const StopOnSignal stop;
  options.stop = stop.flag();
  engine::RunResult r;
  try {
    py::gil_scoped_release free;
    r = engine::RunClosedLoop(*scene, options);
  } catch (const CallFailure& f) {
    if (writer) writer->Abandon();
    RaiseFailure(f);
  } catch (...) {
    if (writer) writer->Abandon();
    throw;
  }
  if (r.status == engine::RunStatus::kInterrupted && writer) writer->Abandon();
  stop.RaiseIfStopped();
  py::dict out = RunResultDict(*scene, r, name);
  if (writer) {
    py::gil_scoped_release free;
    const std::string written = writer->Finish(std::string("status: ") + engine::ToString(r.status));
    py::gil_scoped_acquire gil;
    out["video"] = written;
  }
  return out;
}

}  // namespace

void BindRun(py::module_& m) {
  m.def(
      "run",
      [](const ScenePtr& scene, const py::object& controller, const py::object& estimator, const py::object& on_sample,
         const py::object& frames, bool frames_y12, const std::string& video, bool video_panel, double video_speed) {
        return Run(scene, controller, estimator, on_sample, frames, frames_y12,
                   VideoArgs{video, video_panel, video_speed});
      },
      py::arg("scene"), py::arg("controller"), py::arg("estimator") = py::none(), py::arg("on_sample") = py::none(),
      py::arg("frames") = py::none(), py::arg("frames_y12") = false, py::arg("video") = "",
      py::arg("video_panel") = false, py::arg("video_speed") = 1.0,
      "One closed-loop run: {samples: {column: array}, summary: summary.json's text, warnings, status[, video]}.");
  m.def(
      "controller_names",
      [] {
        std::vector<std::string> names;
        for (const control::ControllerInfo& c : control::Controllers()) names.emplace_back(c.name);
        return names;
      },
      "The registered controllers' names, in the order of listings and reports.");
}

}  // namespace twin::python
