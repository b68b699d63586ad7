// Scenes from Python: loaded with the command line's checks (engine/scene/scene.h),
// as `twin validate`'s JSON and `twin design`'s.
#include <pybind11/stl.h>

#include "control/design.h"
#include "engine/outputs/design_report.h"
#include "engine/python/bindings.h"

namespace twin::python {

void BindScene(py::module_& m) {
  py::class_<engine::Scene, std::shared_ptr<engine::Scene>>(m, "Scene", "A loaded scene (twin.load_scene).")
      .def_readonly("file", &engine::Scene::file, "the scene's file")
      .def_readonly("overrides", &engine::Scene::overrides, "the key=value settings it was loaded with")
      .def_property_readonly(
          "period_s", [](const engine::Scene& s) { return s.design.sampling.period_s; }, "the sampling period Δ, s")
      .def_property_readonly(
          "duration_s", [](const engine::Scene& s) { return s.simulation.duration_s; }, "the run's duration, s")
      .def_property_readonly(
          "seed", [](const engine::Scene& s) { return s.simulation.seed; }, "the run's seed")
      .def_property_readonly(
          "controller", [](const engine::Scene& s) { return s.simulation.controller; },
          "the controller `twin run` uses")
      .def_property_readonly(
          "state_size", [](const engine::Scene& s) { return s.design.plant.A.rows(); }, "n, the plant's states")
      .def_property_readonly(
          "input_size", [](const engine::Scene& s) { return s.design.plant.B.cols(); }, "m, the plant's inputs")
      .def_property_readonly(
          "cart_pendulum", [](const engine::Scene& s) { return s.cart_pendulum() != nullptr; },
          "the Bullet cart-pendulum plant")
      .def_property_readonly("vision", &engine::Scene::vision_sensing, "the camera is in the loop")
      .def(
          "to_json", [](const engine::Scene& s) { return engine::SceneToJson(s).dump(); },
          "the resolved configuration as `twin validate` prints it, as JSON text")
      .def(
          "design_json",
          [](const engine::Scene& s) {
            py::gil_scoped_release free;
            return engine::DesignToJson(s, control::DesignController(s.design)).dump();
          },
          "the control design as `twin design --json` prints it, as JSON text");
  m.def(
      "load_scene",
      [](const std::string& file, const std::vector<std::string>& overrides) {
        py::gil_scoped_release free;
        return std::make_shared<engine::Scene>(engine::LoadScene(file, overrides));
      },
      py::arg("file"), py::arg("overrides") = std::vector<std::string>{},
      "The scene in `file` with `key=value` overrides, checked as the command line checks it; raises SceneError.");
}

}  // namespace twin::python
