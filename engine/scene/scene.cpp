#include "engine/scene/scene.h"

#include "engine/scene/scene_design.h"

#include <algorithm>

#include "vision/render/renderer.h"
#include "vision/render/rig_meshes.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>

namespace twin::engine {

namespace {

using control::Matrix;

// the links' effects name values their packets have: n states measured, m inputs commanded
void CheckLinkEffects(const Scene& s, const SceneNode& root) {
  const Eigen::Index n = s.design.plant.A.rows(), m = s.design.plant.B.cols();
  for (const auto& [key, effects, size] :
       {std::tuple{"network.sensor_to_controller", &s.network.sensor_to_controller.channel.effects, n},
        std::tuple{"network.controller_to_actuator", &s.network.controller_to_actuator.channel.effects, m}}) {
    const std::string values = std::to_string(size) + (size == n ? " states" : " inputs");
    if (effects->deception)
      for (double e : effects->deception->entries)
        if (e >= static_cast<double>(size))
          YamlReader::FailAt(root, std::string(key) + ".deception.entries",
                             "entry " + std::to_string(static_cast<int>(e)) + " is beyond the packet's " + values);
    if (effects->replay && size == m && effects == &s.network.controller_to_actuator.channel.effects)
      YamlReader::FailAt(root, std::string(key) + ".replay", "a replay is of measurements: sensor_to_controller only");
    if (effects->quantizer)
      if (const auto* u = std::get_if<network::UniformQuantizer>(&*effects->quantizer);
          u && u->min.size() != 1 && static_cast<Eigen::Index>(u->min.size()) != size)
        YamlReader::FailAt(root, std::string(key) + ".quantizer.min",
                           "one range for all values or one per value (" + values + ")");
  }
}

void CheckSensingAndCamera(Scene& s, const SceneNode& root) {
  const Eigen::Index n = s.design.plant.A.rows();
  if (s.sensing_needs_cart_pendulum() && !s.cart_pendulum()) {
    YamlReader::FailAt(
        root, "sensing.source",
        std::string(s.sensing_name()) + " sensing needs the cart-pendulum plant (it reads the bench's bodies)");
  }
  const std::vector<double>& noise = s.sensing.noise_std;
  if (!noise.empty() && static_cast<Eigen::Index>(noise.size()) != n) {
    YamlReader::FailAt(root, "sensing.noise_std", "expected " + std::to_string(n) + " values, one per plant state");
  }
  if (s.sensing.velocity != VelocityEstimate::kSource && !s.cart_pendulum())
    YamlReader::FailAt(root, "sensing.velocity", "a velocity estimate needs the cart-pendulum's state [α, θ, α', θ']");
  if (s.vision_sensing() && s.camera.exposure_s >= s.design.sampling.period_s) {
    YamlReader::FailAt(root, "camera.exposure_s",
                       "the exposure (" + std::to_string(s.camera.exposure_s) +
                           " s) must end before the next trigger, Δ = " + std::to_string(s.design.sampling.period_s) +
                           " s");
  }
}

// The rig description a cart-pendulum names: read as strictly as a scene, its errors
// located in its own file and reported at the scene key that names it.
void ResolveBodies(Scene& s, const SceneNode& root) {
  CartPendulumParams* p = std::get_if<CartPendulumParams>(&s.plant);
  if (p && p->bodies) {
    const std::string& file = p->bodies->file;
    try {
      const SceneNode asset = LoadSceneYaml(file, {});
      p->rig_bodies = rig::Bodies{};
      YamlReader::ReadStruct(asset, p->rig_bodies, ReadContext{std::filesystem::path(file).parent_path().string()});
      if (p->rig_bodies.wall.texture) vision::ReadReflectanceImage(p->rig_bodies.wall.texture->file);
      // the meshes are read whole, an error located at its mesh's key in the asset
      try {
        vision::ReadRigMeshes(p->rig_bodies, vision::RenderView::Native(s.camera), vision::LookAt(s.camera));
      } catch (const vision::MeshError& e) {
        if (e.clutter_index < 0) YamlReader::FailAt(asset, "cart.mesh.file", e.what());
        YamlReader::FailAt(asset.Child("clutter").At(static_cast<size_t>(e.clutter_index)), "mesh.file", e.what());
      }
    } catch (const SceneError& e) {
      YamlReader::FailAt(root, "plant.bodies.file", e.what());
    } catch (const vision::RenderError& e) {
      YamlReader::FailAt(root, "plant.bodies.file", file + ": wall.texture.file: " + e.what());
    } catch (const YAML::Exception& e) {
      YamlReader::FailAt(root, "plant.bodies.file", file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
  }
  // the camera films the bodies the physics moves; the rail reaches beyond the travel
  s.vision.geometry = p ? p->rig_bodies : rig::Bodies{};
  s.vision.geometry.rail_half_length_m =
      (p ? p->rail_half_length_m : CartPendulumParams{}.rail_half_length_m) + s.vision.geometry.rail.overhang_m;
}

void CheckDisturbance(const Scene& s, const SceneNode& root) {
  const DisturbanceConfig& d = s.disturbance;
  const bool pendulum = s.cart_pendulum() != nullptr;
  if (!pendulum && !d.impulses.empty())
    YamlReader::FailAt(root, "disturbance.impulses", "impulses act on the cart-pendulum plant only");
  if (!pendulum && !std::holds_alternative<NoForce>(d.force)) {
    YamlReader::FailAt(root, "disturbance.force", "a force disturbance acts on the cart-pendulum plant only");
  }
  if (const SineDisturbanceConfig* w = d.sine_w()) {
    if (pendulum)
      YamlReader::FailAt(root, "disturbance.w",
                         "w(t) enters through D of an LTI plant; use 'force' for the cart-pendulum");
    const Matrix& D = s.design.plant.D;
    if (D.size() == 0) YamlReader::FailAt(root, "disturbance.w", "w(t) needs the plant's disturbance matrix D");
    if (w->amplitude.size() != 1 && static_cast<Eigen::Index>(w->amplitude.size()) != D.cols()) {
      YamlReader::FailAt(root, "disturbance.w.amplitude", "expected one amplitude per column of D");
    }
  }
}

// a registered controller the scene can run
void CheckController(const Scene& s, const SceneNode& root, const std::string& key, const std::string& name) {
  const control::ControllerInfo* info = control::FindController(name);
  if (!info) YamlReader::FailAt(root, key, "'" + name + "' is not one of: " + control::ControllerNames());
  if (info->needs_baseline && !s.design.baseline.enabled)
    YamlReader::FailAt(root, key, "the " + name + " controller needs a 'baseline' section of type lqr");
}

void ResolveRun(Scene& s, const SceneNode& root) {
  const Eigen::Index n = s.design.plant.A.rows();
  std::vector<double>& x0 = s.simulation.initial_state;
  if (x0.empty()) x0.assign(static_cast<size_t>(n), 0.0);
  if (static_cast<Eigen::Index>(x0.size()) != n)
    YamlReader::FailAt(root, "simulation.initial_state",
                       "expected " + std::to_string(n) + " values, one per plant state");
  CheckController(s, root, "simulation.controller", s.simulation.controller);
  std::vector<std::string>& list = s.bench.controllers;
  if (list.empty()) {
    // by default the bench compares every registered controller the scene can run
    for (const control::ControllerInfo& c : control::Controllers())
      if (!c.needs_baseline || s.design.baseline.enabled) list.emplace_back(c.name);
  }
  for (size_t i = 0; i < list.size(); ++i) {
    CheckController(s, root, "bench.controllers", list[i]);
    for (size_t j = 0; j < i; ++j)
      if (list[j] == list[i]) YamlReader::FailAt(root, "bench.controllers", "'" + list[i] + "' is listed twice");
  }
  std::string& base = s.bench.normalize_to;
  if (base.empty()) {
    const control::ControllerInfo* baseline = control::BaselineController();
    if (baseline && std::find(list.begin(), list.end(), baseline->name) != list.end()) base = baseline->name;
  } else if (std::find(list.begin(), list.end(), base) == list.end()) {
    YamlReader::FailAt(root, "bench.normalize_to", "'" + base + "' is not among bench.controllers");
  }
}

// A replayed trace is read once the run's last packet is known, only its rows up to
// it kept (`read`: the reading's problem), and must cover every packet the run sends:
// k = 0 .. last
void CheckTrace(const SceneNode& root, const std::string& key, const std::string& file,
                const std::optional<core::Problem>& read, const network::Trace* trace, std::int64_t last) {
  if (read) YamlReader::FailAt(root, key, read->message);
  if (!trace || last < 0) return;
  const auto begin = trace->lower_bound(0), end = trace->upper_bound(last);
  if (std::distance(begin, end) == last + 1) return;
  std::int64_t missing = 0;
  for (auto it = begin; it != end && it->first == missing; ++it) ++missing;
  YamlReader::FailAt(root, key,
                     file + ": the trace has no row for k = " + std::to_string(missing) + "; the run needs k = 0.." +
                         std::to_string(last));
}

void ReadReplays(Scene& s, const SceneNode& root, std::optional<std::int64_t> packets) {
  const std::int64_t last =
      packets ? *packets - 1
              : static_cast<std::int64_t>(std::floor(s.simulation.duration_s / s.design.sampling.period_s + 1e-9));
  // a trace the run does not use (the other sensing's) is read, not held to cover it
  auto replay = [&](const std::string& key, network::DelayModelConfig& d, std::int64_t up_to, bool used = true) {
    if (auto* r = std::get_if<network::ReplayDelay>(&d)) {
      const auto problem = r->Read(std::max<std::int64_t>(up_to, 0));
      CheckTrace(root, key + ".file", r->file, problem, r->trace.get(), used ? up_to : -1);
    }
  };
  for (auto [name, c] : {std::pair{"network.sensor_to_controller", &s.network.sensor_to_controller.channel},
                         std::pair{"network.controller_to_actuator", &s.network.controller_to_actuator.channel}}) {
    replay(std::string(name) + ".delay", c->delay, last);
    if (c->jitter) replay(std::string(name) + ".jitter", *c->jitter, last);
  }
  const bool vision = s.vision_sensing();
  replay("sensing.processing_delay", s.sensing.processing_delay, last,
         std::holds_alternative<GroundTruthSource>(s.sensing.source));
  replay("sensing.encoder.processing_delay", s.sensing.encoder.processing_delay, last,
         std::holds_alternative<EncoderSource>(s.sensing.source));
  // frames k = 0 .. last-1 are taken (the exposure after the last trigger ends after the run)
  if (auto* m = std::get_if<ModelCompute>(&s.vision.compute_time))
    replay("vision.compute_time.delay", m->delay, last - 1, vision);
  if (auto* r = std::get_if<ReplayCompute>(&s.vision.compute_time)) {
    const auto problem = r->Read(std::max<std::int64_t>(last - 1, 0));
    CheckTrace(root, "vision.compute_time.file", r->file, problem, r->trace.get(), vision ? last - 1 : -1);
  }
}

// a scene that loads can be designed: design errors at the section that causes them
void CheckDesign(const Scene& s, const SceneNode& root) {
  try {
    control::DesignController(s.design);
  } catch (const control::DesignError& e) {
    using Part = control::DesignError::Part;
    const char* section = "controller";
    switch (e.part()) {
      case Part::kPlant: section = "plant"; break;
      case Part::kSampling: section = "sampling"; break;
      case Part::kBaseline: section = "baseline"; break;
      case Part::kAnalysis: section = "analysis"; break;
      case Part::kController: section = "controller"; break;
    }
    root.Child(section).Fail(e.what());
  }
}

}  // namespace

void ResolveScene(Scene& s, const SceneNode& root, std::optional<std::int64_t> packets) {
  ResolveBodies(s, root);
  ReadReplays(s, root, packets);
  s.design.plant = DesignModel(s.plant);
  ResolveController(s, root);
  ResolveBaseline(s, root);
  CheckSensingAndCamera(s, root);
  CheckLinkEffects(s, root);
  CheckDisturbance(s, root);
  ResolveRun(s, root);
  CheckDesign(s, root);
}

namespace {

Scene LoadOne(const std::string& file, const std::vector<std::string>& overrides, std::optional<std::int64_t> packets,
              SceneNode* root_out) {
  const SceneNode root = LoadSceneYaml(file, overrides);
  Scene scene;
  const ReadContext context{std::filesystem::path(file).parent_path().string()};
  try {
    YamlReader::ReadStruct(root, scene, context);
  } catch (const YAML::Exception& e) {
    // a shape yaml-cpp itself cannot take (a user's file, never a crash)
    throw SceneError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " +
                     e.msg);
  }
  scene.file = file;
  scene.overrides = overrides;
  ResolveScene(scene, root, packets);
  if (root_out) *root_out = root;
  return scene;
}

std::string Setting(const std::string& key, const std::string& value) { return key + "=" + value; }

// every value of a sweep or margin must give a scene that loads: its errors are
// reported at the axis that asks for it
void CheckBenchKeys(const Scene& s, const SceneNode& root) {
  auto check = [&](const std::string& at, const std::string& key, const std::string& value, bool numeric) {
    if (key == kDelayScaleKey) {
      char* end = nullptr;
      const double f = std::strtod(value.c_str(), &end);
      if (end == value.c_str() || *end != '\0' || !(f > 0))
        YamlReader::FailAt(root, at, "a delay scale must be a number > 0");
      return;
    }
    std::vector<std::string> o = s.overrides;
    o.push_back(Setting(key, value));
    try {
      LoadOne(s.file, o, std::nullopt, nullptr);
    } catch (const core::UserError& e) {
      YamlReader::FailAt(root, at, "with " + Setting(key, value) + ": " + e.what());
    }
    if (numeric) {
      char* end = nullptr;
      std::strtod(value.c_str(), &end);
      if (end == value.c_str()) YamlReader::FailAt(root, at, "'" + key + "' is not a numeric key");
    }
  };
  if (s.bench.sweep) {
    for (size_t i = 0; i < s.bench.sweep->axes.size(); ++i) {
      const SweepAxis& a = s.bench.sweep->axes[i];
      for (const std::string& v : a.Values()) check("bench.sweep.axes", a.key, v, false);
    }
  }
  if (const auto& m = s.bench.margin) {
    if (m->at_sweep_points && s.bench.sweep)
      for (const SweepAxis& a : s.bench.sweep->axes)
        if (a.key == m->key) YamlReader::FailAt(root, "bench.margin.key", "'" + m->key + "' is also a sweep axis");
    check("bench.margin.lo", m->key, OverrideNumber(m->lo), true);
    check("bench.margin.hi", m->key, OverrideNumber(m->hi), true);
  }
}

}  // namespace

Scene LoadScene(const std::string& file, const std::vector<std::string>& overrides,
                std::optional<std::int64_t> packets) {
  SceneNode root(YAML::Node(), nullptr, "");
  Scene scene = LoadOne(file, overrides, packets, &root);
  CheckBenchKeys(scene, root);
  return scene;
}

Scene LoadScenePoint(const std::string& file, const std::vector<std::string>& overrides) {
  return LoadOne(file, overrides, std::nullopt, nullptr);
}

nlohmann::ordered_json SceneToJson(const Scene& scene) { return JsonWriter::Write(scene); }

std::string SceneKeyReference() {
  return "### Scene\n\n" + DocWriter::Document("", Scene{}) +
         "\n### A rig description (`plant.bodies.file`, e.g. `assets/rig/nipvss.yaml`)\n\n"
         "Its sizes are bounded as a bench in a room is: a body at most 10 m, a wall, a table or a picture on\n"
         "the wall at most 100 m, a cart at most 1000 kg.\n\n" +
         DocWriter::Document("", rig::Bodies{});
}

}  // namespace twin::engine
