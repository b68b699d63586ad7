#include "engine/scene/scene.h"

#include <cmath>
#include <complex>
#include <filesystem>

#include "control/controller.h"
#include "network/trace_io.h"

namespace twin::engine {
namespace {

using control::Matrix;

CartPendulumParams ReadCartPendulum(const SceneNode& n) {
  n.AllowKeys({"type", "pendulum_mass_kg", "com_length_m", "inertia_pivot_kgm2", "gravity_mps2", "cart_mass_kg",
               "rail_half_length_m", "pivot_friction_Nms_per_rad"});
  CartPendulumParams p;
  p.pendulum_mass_kg = n.PositiveDouble("pendulum_mass_kg", p.pendulum_mass_kg);
  p.com_length_m = n.PositiveDouble("com_length_m", p.com_length_m);
  p.inertia_pivot_kgm2 = n.PositiveDouble("inertia_pivot_kgm2", p.inertia_pivot_kgm2);
  p.gravity_mps2 = n.PositiveDouble("gravity_mps2", p.gravity_mps2);
  p.cart_mass_kg = n.PositiveDouble("cart_mass_kg", p.cart_mass_kg);
  p.rail_half_length_m = n.PositiveDouble("rail_half_length_m", p.rail_half_length_m);
  p.pivot_friction_Nms_per_rad = n.NonNegativeDouble("pivot_friction_Nms_per_rad", p.pivot_friction_Nms_per_rad);
  const double ml2 = p.pendulum_mass_kg * p.com_length_m * p.com_length_m;
  if (p.inertia_pivot_kgm2 < ml2) {
    n.Child("inertia_pivot_kgm2").Fail("J about the pivot must be at least m l² = " + std::to_string(ml2) + " kg m²");
  }
  return p;
}

control::PlantModel ReadLti(const SceneNode& n) {
  n.AllowKeys({"type", "A", "B", "D"});
  control::PlantModel p;
  p.A = n.Child("A").AsMatrix();
  if (p.A.rows() != p.A.cols()) n.Child("A").Fail("A must be square");
  p.B = n.Child("B").AsMatrix();
  if (p.B.rows() != p.A.rows()) n.Child("B").Fail("B must have as many rows as A (" + std::to_string(p.A.rows()) + ")");
  if (auto d = n.Optional("D")) {
    p.D = d->AsMatrix();
    if (p.D.rows() != p.A.rows()) d->Fail("D must have as many rows as A");
  }
  return p;
}

// a square matrix from either a full matrix or the list of its diagonal
Matrix ReadWeight(const SceneNode& n, Eigen::Index size) {
  Matrix M = n.AsMatrix();
  if (M.rows() == 1 && M.cols() == size && size > 1) return Matrix(M.row(0).transpose().asDiagonal());
  if (M.rows() == 1 && M.cols() == 1 && size == 1) return M;
  if (M.rows() != size || M.cols() != size) {
    n.Fail("expected a " + std::to_string(size) + "×" + std::to_string(size) + " matrix or a list of its " +
           std::to_string(size) + " diagonal entries");
  }
  return M;
}

control::Poles ReadPoles(const SceneNode& n, bool continuous, double period_s) {
  if (!n.IsSequence()) n.Fail("expected a list of poles");
  control::Poles poles;
  for (size_t i = 0; i < n.size(); ++i) {
    const SceneNode e = n.At(i);
    std::complex<double> p;
    if (e.IsSequence()) {
      const auto v = e.AsDoubleList();
      if (v.size() != 2) e.Fail("a complex pole is written [real, imag]");
      p = {v[0], v[1]};
    } else {
      p = e.AsDouble();
    }
    if (continuous) p = std::exp(p * period_s);
    if (!(std::abs(p) < 1.0)) e.Fail("a discrete-time pole must lie inside the unit circle (|z| < 1)");
    poles.push_back(p);
  }
  return poles;
}

void ReadController(const SceneNode& n, control::DesignSpec* spec) {
  n.AllowKeys({"design", "poles", "poles_s", "gain", "Q", "R"});
  control::ControllerSpec& c = spec->controller;
  const std::string design = n.Enum("design", {"poles", "gain", "dlqr", "reduced"});
  const double period_s = spec->sampling.period_s;
  auto read_poles = [&]() {
    if (n.Has("poles") == n.Has("poles_s")) n.Fail("give exactly one of 'poles' (z-plane) or 'poles_s' (s-plane, mapped by e^{sΔ})");
    c.poles = n.Has("poles") ? ReadPoles(n.Child("poles"), false, period_s) : ReadPoles(n.Child("poles_s"), true, period_s);
  };
  if (design == "poles") {
    c.method = control::GainMethod::kPoles;
    read_poles();
  } else if (design == "reduced") {
    c.method = control::GainMethod::kReduced;
    read_poles();
  } else if (design == "gain") {
    c.method = control::GainMethod::kGain;
    c.gain = n.Child("gain").AsMatrix();
  } else {
    c.method = control::GainMethod::kDlqr;
    const Eigen::Index m = spec->plant.B.cols();
    const Eigen::Index dim = spec->plant.A.rows() + m * control::HistoryLength(spec->sampling.N1, spec->sampling.N2, spec->sampling.short_tail);
    c.Q = ReadWeight(n.Child("Q"), dim);
    c.R = ReadWeight(n.Child("R"), m);
  }
}

void ReadBaseline(const SceneNode& n, const PlantConfig& plant, control::DesignSpec* spec) {
  n.AllowKeys({"type", "model", "Q", "R", "gain"});
  const std::string type = n.Enum("type", {"lqr", "none"}, "lqr");
  control::BaselineSpec& b = spec->baseline;
  b.enabled = type == "lqr";
  if (!b.enabled) return;
  b.model = spec->plant;
  if (auto model = n.Optional("model")) {
    if (plant.kind == PlantConfig::Kind::kCartPendulum) {
      model->AllowKeys({"lmg_over_J", "ml_over_J"});
      b.model = control::CartPendulumModel(model->PositiveDouble("lmg_over_J"), model->PositiveDouble("ml_over_J"));
    } else {
      b.model = ReadLti(*model);
    }
  }
  const Eigen::Index n_x = spec->plant.A.rows(), m = spec->plant.B.cols();
  if (auto gain = n.Optional("gain")) {
    b.gain = gain->AsMatrix();
    if (b.gain.rows() != m || b.gain.cols() != n_x) gain->Fail("expected a " + std::to_string(m) + "×" + std::to_string(n_x) + " gain");
    if (n.Has("Q") || n.Has("R")) n.Fail("give either 'gain' or the weights 'Q' and 'R', not both");
    return;
  }
  b.Q = ReadWeight(n.Child("Q"), n_x);
  b.R = ReadWeight(n.Child("R"), m);
}

std::array<double, 3> ReadPoint(const SceneNode& n) {
  const std::vector<double> v = n.AsDoubleList();
  if (v.size() != 3) n.Fail("expected [x, y, z] in metres");
  return {v[0], v[1], v[2]};
}

void ReadCamera(const SceneNode& n, vision::CameraConfig* c) {
  n.AllowKeys({"model", "focal_length_mm", "position_m", "look_at_m", "exposure_s", "subframes", "motion_blur", "readout_s",
               "link_rate_bps", "illumination", "noise"});
  n.Enum("model", {"acA640-120gm"}, "acA640-120gm");
  c->focal_length_m = n.DoubleIn("focal_length_mm", 1.0, 100.0, c->focal_length_m * 1e3) * 1e-3;
  if (auto p = n.Optional("position_m")) c->position_m = ReadPoint(*p);
  if (auto p = n.Optional("look_at_m")) c->look_at_m = ReadPoint(*p);
  c->exposure_s = n.DoubleIn("exposure_s", 1e-5, 0.1, c->exposure_s);
  c->subframes = static_cast<int>(n.IntIn("subframes", 1, 32, c->subframes));
  c->motion_blur = n.Bool("motion_blur", c->motion_blur);
  c->readout_s = n.NonNegativeDouble("readout_s", c->readout_s);
  c->link_rate_bps = n.PositiveDouble("link_rate_bps", c->link_rate_bps);
  c->illumination = n.DoubleIn("illumination", 0.05, 1.0, c->illumination);
  if (auto noise = n.Optional("noise")) {
    noise->AllowKeys({"enabled", "full_well_e", "read_noise_e", "dark_offset_dn"});
    c->noise.enabled = noise->Bool("enabled", c->noise.enabled);
    c->noise.full_well_e = noise->PositiveDouble("full_well_e", c->noise.full_well_e);
    c->noise.read_noise_e = noise->NonNegativeDouble("read_noise_e", c->noise.read_noise_e);
    c->noise.dark_offset_dn = noise->DoubleIn("dark_offset_dn", 0.0, 64.0, c->noise.dark_offset_dn);
  }
}

void ReadVision(const SceneNode& n, const std::string& scene_dir, VisionConfig* v) {
  n.AllowKeys({"canny_low", "canny_high", "hough_threshold", "roi_margin_rad", "compute_time"});
  vision::EstimatorConfig& e = v->estimator;
  e.canny_low = n.DoubleIn("canny_low", 1.0, 1000.0, e.canny_low);
  e.canny_high = n.DoubleIn("canny_high", 1.0, 1000.0, e.canny_high);
  if (e.canny_high < e.canny_low) n.Child("canny_high").Fail("must be ≥ canny_low");
  e.hough_threshold = static_cast<int>(n.IntIn("hough_threshold", 1, 1000, e.hough_threshold));
  e.roi_margin_rad = n.DoubleIn("roi_margin_rad", 0.02, 1.5, e.roi_margin_rad);
  if (auto ct = n.Optional("compute_time")) {
    ct->AllowKeys({"mode", "scale", "offset_s", "delay", "file"});
    ComputeTimeConfig& c = v->compute_time;
    const std::string mode = ct->Enum("mode", {"measured", "model", "replay"}, "measured");
    if (mode == "measured") {
      c.mode = ComputeTimeConfig::Mode::kMeasured;
      c.scale = ct->DoubleIn("scale", 0.0, 1000.0, 1.0);
      c.offset_s = ct->NonNegativeDouble("offset_s", 0.0);
    } else if (mode == "model") {
      c.mode = ComputeTimeConfig::Mode::kModel;
      c.model = ReadDelayModel(ct->Child("delay"), scene_dir, kVisionCompute);
    } else {
      c.mode = ComputeTimeConfig::Mode::kReplay;
      std::filesystem::path file = ct->Child("file").AsString();
      if (file.is_relative() && !scene_dir.empty()) file = std::filesystem::path(scene_dir) / file;
      c.replay_file = std::filesystem::absolute(file).lexically_normal().string();
      try {
        c.replay = std::make_shared<network::Trace>(network::ReadTraceCsv(file.string(), kVisionCompute));
      } catch (const network::NetworkError& err) {
        ct->Child("file").Fail(err.what());
      }
    }
  }
}

void ReadDisturbance(const SceneNode& n, Scene& scene, bool pendulum) {
  n.AllowKeys({"impulses", "force", "w"});
  DisturbanceConfig& d = scene.disturbance;
  if (auto imp = n.Optional("impulses")) {
    if (!imp->IsSequence()) imp->Fail("expected a list of {time_s, angular_impulse_Nms}");
    for (size_t i = 0; i < imp->size(); ++i) {
      const SceneNode e = imp->At(i);
      e.AllowKeys({"time_s", "angular_impulse_Nms"});
      d.impulses.push_back({e.NonNegativeDouble("time_s"), e.Double("angular_impulse_Nms")});
    }
    if (!pendulum && !d.impulses.empty()) imp->Fail("impulses act on the cart-pendulum plant only");
  }
  if (auto f = n.Optional("force")) {
    if (!pendulum) f->Fail("a force disturbance acts on the cart-pendulum plant only");
    f->AllowKeys({"type", "amplitude_N", "frequency_rad_s", "phase_rad", "hold_s"});
    const std::string type = f->Enum("type", {"none", "sine", "random"});
    ForceDisturbanceConfig& c = d.force;
    c.kind = type == "sine" ? ForceDisturbanceConfig::Kind::kSine
             : type == "random" ? ForceDisturbanceConfig::Kind::kRandom
                                : ForceDisturbanceConfig::Kind::kNone;
    c.amplitude_N = f->NonNegativeDouble("amplitude_N", 0.0);
    c.frequency_rad_s = f->NonNegativeDouble("frequency_rad_s", 0.0);
    c.phase_rad = f->Double("phase_rad", 0.0);
    c.hold_s = f->PositiveDouble("hold_s", c.hold_s);
  }
  if (auto w = n.Optional("w")) {
    if (pendulum) w->Fail("w(t) enters through D of an LTI plant; use 'force' for the cart-pendulum");
    if (scene.design.plant.D.size() == 0) w->Fail("w(t) needs the plant's disturbance matrix D");
    w->AllowKeys({"type", "amplitude", "frequency_rad_s", "phase_rad"});
    w->Enum("type", {"sine"}, "sine");
    SineDisturbanceConfig& c = d.w;
    c.enabled = true;
    const SceneNode amp = w->Child("amplitude");
    c.amplitude = amp.IsSequence() ? amp.AsDoubleList() : std::vector<double>{amp.AsDouble()};
    if (amp.IsSequence() && static_cast<Eigen::Index>(c.amplitude.size()) != scene.design.plant.D.cols()) {
      amp.Fail("expected one amplitude per column of D");
    }
    c.frequency_rad_s = w->NonNegativeDouble("frequency_rad_s");
    c.phase_rad = w->Double("phase_rad", 0.0);
  }
}

// a registered controller's name; one that uses the LQR gain needs the baseline
std::string ReadControllerName(const SceneNode& n, const control::DesignSpec& spec) {
  const std::string name = n.AsString();
  const control::ControllerInfo* info = control::FindController(name);
  if (!info) n.Fail("'" + name + "' is not one of: " + control::ControllerNames());
  if (info->needs_baseline && !spec.baseline.enabled) n.Fail("the " + name + " controller needs a 'baseline' section of type lqr");
  return name;
}

}  // namespace

control::PlantModel CartPendulumParams::Linearized() const {
  const double J = inertia_pivot_kgm2;
  return control::CartPendulumModel(com_length_m * pendulum_mass_kg * gravity_mps2 / J, pendulum_mass_kg * com_length_m / J);
}

Scene LoadScene(const std::string& file, const std::vector<std::string>& overrides) {
  const SceneNode root = LoadSceneYaml(file, overrides);
  root.AllowKeys({"plant", "sampling", "controller", "baseline", "analysis", "network", "actuator", "sensing",
                  "camera", "vision", "disturbance", "simulation", "bench"});
  Scene scene;
  scene.file = file;

  const SceneNode plant = root.Child("plant");
  const std::string type = plant.Enum("type", {"cart_pendulum", "lti"});
  if (type == "cart_pendulum") {
    scene.plant.kind = PlantConfig::Kind::kCartPendulum;
    scene.plant.pendulum = ReadCartPendulum(plant);
    scene.plant.linearized = scene.plant.pendulum.Linearized();
  } else {
    scene.plant.kind = PlantConfig::Kind::kLti;
    scene.plant.lti = ReadLti(plant);
  }
  control::DesignSpec& spec = scene.design;
  spec.plant = scene.plant.Model();

  const SceneNode sampling = root.Child("sampling");
  sampling.AllowKeys({"period_s", "N1", "N2", "tau_ca_nominal_s", "short_tail"});
  spec.sampling.period_s = sampling.PositiveDouble("period_s");
  spec.sampling.N1 = static_cast<int>(sampling.IntIn("N1", 1, 50));
  spec.sampling.N2 = static_cast<int>(sampling.IntIn("N2", 1, 50));
  spec.sampling.tau_ca_nominal_s = sampling.NonNegativeDouble("tau_ca_nominal_s");
  spec.sampling.short_tail = sampling.Bool("short_tail", false);
  if (const std::string why = control::CheckNominalDelay(spec.sampling.period_s, spec.sampling.tau_ca_nominal_s, spec.sampling.N2);
      !why.empty()) {
    sampling.Child("tau_ca_nominal_s").Fail(why);
  }

  ReadController(root.Child("controller"), &spec);
  if (auto baseline = root.Optional("baseline")) ReadBaseline(*baseline, scene.plant, &spec);

  if (auto analysis = root.Optional("analysis")) {
    analysis->AllowKeys({"epsilon", "gamma"});
    spec.analysis.epsilon = analysis->PositiveDouble("epsilon", spec.analysis.epsilon);
    spec.analysis.gamma = analysis->PositiveDouble("gamma", spec.analysis.gamma);
  }

  const std::string scene_dir = std::filesystem::path(file).parent_path().string();
  if (auto net = root.Optional("network")) scene.network = ReadNetwork(*net, scene_dir);

  const bool pendulum = scene.plant.kind == PlantConfig::Kind::kCartPendulum;
  if (auto act = root.Optional("actuator")) {
    if (!pendulum) act->Fail("the actuator section applies to the cart-pendulum plant only");
    act->AllowKeys({"lag_s", "max_accel_mps2", "max_speed_mps"});
    scene.actuator.lag_s = act->NonNegativeDouble("lag_s", scene.actuator.lag_s);
    scene.actuator.max_accel_mps2 = act->PositiveDouble("max_accel_mps2", scene.actuator.max_accel_mps2);
    scene.actuator.max_speed_mps = act->PositiveDouble("max_speed_mps", scene.actuator.max_speed_mps);
  }

  if (auto sensing = root.Optional("sensing")) {
    sensing->AllowKeys({"source", "processing_delay", "noise_std"});
    const std::string source = sensing->Enum("source", {"ground_truth", "vision"}, "ground_truth");
    scene.sensing.source = source == "vision" ? SensingConfig::Source::kVision : SensingConfig::Source::kGroundTruth;
    if (scene.sensing.source == SensingConfig::Source::kVision && !pendulum) {
      sensing->Child("source").Fail("vision sensing needs the cart-pendulum plant (the camera films a bench)");
    }
    if (auto d = sensing->Optional("processing_delay")) scene.sensing.processing_delay = ReadDelayModel(*d, scene_dir, "processing");
    if (auto noise = sensing->Optional("noise_std")) {
      scene.sensing.noise_std = noise->AsDoubleList();
      if (static_cast<Eigen::Index>(scene.sensing.noise_std.size()) != spec.plant.A.rows()) {
        noise->Fail("expected " + std::to_string(spec.plant.A.rows()) + " values, one per plant state");
      }
      for (size_t i = 0; i < scene.sensing.noise_std.size(); ++i)
        if (scene.sensing.noise_std[i] < 0) noise->At(i).Fail("a standard deviation must be ≥ 0");
    }
  }

  if (auto cam = root.Optional("camera")) ReadCamera(*cam, &scene.camera);
  if (auto vis = root.Optional("vision")) ReadVision(*vis, scene_dir, &scene.vision);
  scene.vision.geometry.rail_half_length_m = scene.plant.pendulum.rail_half_length_m + 0.05;
  scene.vision.geometry.rod_length_m = 2 * scene.plant.pendulum.com_length_m;
  try {
    vision::LookAt(scene.camera);
  } catch (const std::invalid_argument& e) {
    root.Child("camera").Fail(e.what());
  }
  if (scene.sensing.source == SensingConfig::Source::kVision && scene.camera.exposure_s >= spec.sampling.period_s) {
    root.Child("camera").Fail("the exposure (" + std::to_string(scene.camera.exposure_s) +
                              " s) must end before the next trigger, Δ = " + std::to_string(spec.sampling.period_s) + " s");
  }

  if (auto dist = root.Optional("disturbance")) ReadDisturbance(*dist, scene, pendulum);

  if (auto sim = root.Optional("simulation")) {
    sim->AllowKeys({"duration_s", "seed", "initial_state", "physics_rate_hz", "controller", "fall_angle_rad", "divergence_norm"});
    SimulationConfig& s = scene.simulation;
    s.duration_s = sim->PositiveDouble("duration_s", s.duration_s);
    s.seed = static_cast<std::uint64_t>(sim->IntIn("seed", 0, (1LL << 62), 1));
    s.physics_rate_hz = sim->DoubleIn("physics_rate_hz", 10.0, 1e6, s.physics_rate_hz);
    if (auto c = sim->Optional("controller")) s.controller = ReadControllerName(*c, spec);
    s.fall_angle_rad = sim->DoubleIn("fall_angle_rad", 0.01, 3.2, s.fall_angle_rad);
    s.divergence_norm = sim->PositiveDouble("divergence_norm", s.divergence_norm);
    if (auto x0 = sim->Optional("initial_state")) {
      s.initial_state = x0->AsDoubleList();
      if (static_cast<Eigen::Index>(s.initial_state.size()) != spec.plant.A.rows()) {
        x0->Fail("expected " + std::to_string(spec.plant.A.rows()) + " values, one per plant state");
      }
    }
  }
  if (scene.simulation.initial_state.empty()) scene.simulation.initial_state.assign(spec.plant.A.rows(), 0.0);

  // by default the bench compares every registered controller the scene can run
  scene.bench.controllers.clear();
  for (const control::ControllerInfo& c : control::Controllers())
    if (!c.needs_baseline || spec.baseline.enabled) scene.bench.controllers.emplace_back(c.name);
  if (auto bench = root.Optional("bench")) {
    bench->AllowKeys({"seeds", "first_seed", "controllers", "sweep"});
    BenchConfig& b = scene.bench;
    b.seeds = static_cast<int>(bench->IntIn("seeds", 1, 100000, b.seeds));
    b.first_seed = static_cast<std::uint64_t>(bench->IntIn("first_seed", 0, (1LL << 62), 1));
    if (auto list = bench->Optional("controllers")) {
      if (!list->IsSequence() || list->size() == 0) list->Fail("expected a list of controllers");
      b.controllers.clear();
      for (size_t i = 0; i < list->size(); ++i) {
        b.controllers.push_back(ReadControllerName(list->At(i), spec));
        for (size_t j = 0; j < i; ++j)
          if (b.controllers[j] == b.controllers[i]) list->At(i).Fail("'" + b.controllers[i] + "' is listed twice");
      }
    }
    if (auto sweep = bench->Optional("sweep")) {
      sweep->AllowKeys({"scales", "actuator", "duration_s"});
      b.sweep_scales = sweep->Child("scales").AsDoubleList();
      for (size_t i = 0; i < b.sweep_scales.size(); ++i)
        if (!(b.sweep_scales[i] > 0)) sweep->Child("scales").At(i).Fail("a delay scale must be > 0");
      b.sweep_actuator = sweep->Bool("actuator", false);
      b.sweep_duration_s = sweep->PositiveDouble("duration_s", b.sweep_duration_s);
    }
  }

  // a scene that loads can be designed: report design errors at the section that causes them
  try {
    control::DesignController(spec);
  } catch (const control::DesignError& e) {
    using Part = control::DesignError::Part;
    switch (e.part()) {
      case Part::kPlant: plant.Fail(e.what());
      case Part::kSampling: sampling.Fail(e.what());
      case Part::kBaseline: root.Child("baseline").Fail(e.what());
      case Part::kAnalysis: root.Child("analysis").Fail(e.what());
      case Part::kController: root.Child("controller").Fail(e.what());
    }
  }
  return scene;
}

}  // namespace twin::engine

namespace twin::engine {

nlohmann::json MatrixToJson(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json SceneToJson(const Scene& scene) {
  nlohmann::json j;
  const bool pendulum = scene.plant.kind == PlantConfig::Kind::kCartPendulum;
  const control::DesignSpec& d = scene.design;
  nlohmann::json& plant = j["plant"];
  if (scene.plant.kind == PlantConfig::Kind::kCartPendulum) {
    const CartPendulumParams& p = scene.plant.pendulum;
    plant = {{"type", "cart_pendulum"},
             {"pendulum_mass_kg", p.pendulum_mass_kg},
             {"com_length_m", p.com_length_m},
             {"inertia_pivot_kgm2", p.inertia_pivot_kgm2},
             {"gravity_mps2", p.gravity_mps2},
             {"cart_mass_kg", p.cart_mass_kg},
             {"rail_half_length_m", p.rail_half_length_m},
             {"pivot_friction_Nms_per_rad", p.pivot_friction_Nms_per_rad}};
  } else {
    plant = {{"type", "lti"}, {"A", MatrixToJson(d.plant.A)}, {"B", MatrixToJson(d.plant.B)}};
    if (d.plant.D.size() > 0) plant["D"] = MatrixToJson(d.plant.D);
  }
  j["sampling"] = {{"period_s", d.sampling.period_s},
                   {"N1", d.sampling.N1},
                   {"N2", d.sampling.N2},
                   {"tau_ca_nominal_s", d.sampling.tau_ca_nominal_s},
                   {"short_tail", d.sampling.short_tail}};
  static const char* kMethods[] = {"poles", "gain", "dlqr", "reduced"};
  nlohmann::json& c = j["controller"];
  c["design"] = kMethods[static_cast<int>(d.controller.method)];
  if (!d.controller.poles.empty()) {
    nlohmann::json poles = nlohmann::json::array();
    for (const auto& p : d.controller.poles) poles.push_back({p.real(), p.imag()});
    c["poles"] = poles;
  }
  if (d.controller.gain.size() > 0) c["gain"] = MatrixToJson(d.controller.gain);
  if (d.controller.Q.size() > 0) c["Q"] = MatrixToJson(d.controller.Q);
  if (d.controller.R.size() > 0) c["R"] = MatrixToJson(d.controller.R);
  if (d.baseline.enabled) {
    // the baseline's design model in the plant's own terms: (90)'s coefficients, or A, B
    const control::PlantModel& bm = d.baseline.model;
    j["baseline"] = {{"type", "lqr"},
                     {"model", pendulum ? nlohmann::json{{"lmg_over_J", bm.A(3, 1)}, {"ml_over_J", bm.B(3, 0)}}
                                        : nlohmann::json{{"A", MatrixToJson(bm.A)}, {"B", MatrixToJson(bm.B)}}}};
    if (d.baseline.gain.size() > 0) {
      j["baseline"]["gain"] = MatrixToJson(d.baseline.gain);
    } else {
      j["baseline"]["Q"] = MatrixToJson(d.baseline.Q);
      j["baseline"]["R"] = MatrixToJson(d.baseline.R);
    }
  } else {
    j["baseline"] = {{"type", "none"}};
  }
  j["analysis"] = {{"epsilon", d.analysis.epsilon}, {"gamma", d.analysis.gamma}};
  j["network"] = NetworkToJson(scene.network);
  if (pendulum) {
    j["actuator"] = {{"lag_s", scene.actuator.lag_s}, {"max_accel_mps2", scene.actuator.max_accel_mps2},
                     {"max_speed_mps", scene.actuator.max_speed_mps}};
  }
  const bool vision_sensing = scene.sensing.source == SensingConfig::Source::kVision;
  j["sensing"] = {{"source", vision_sensing ? "vision" : "ground_truth"},
                  {"processing_delay", DelayModelToJson(scene.sensing.processing_delay)}};
  if (!scene.sensing.noise_std.empty()) j["sensing"]["noise_std"] = scene.sensing.noise_std;
  const vision::CameraConfig& cam = scene.camera;
  j["camera"] = {{"model", "acA640-120gm"}, {"focal_length_mm", cam.focal_length_m * 1e3}, {"position_m", cam.position_m}, {"look_at_m", cam.look_at_m},
                 {"exposure_s", cam.exposure_s}, {"subframes", cam.subframes}, {"motion_blur", cam.motion_blur},
                 {"readout_s", cam.readout_s}, {"link_rate_bps", cam.link_rate_bps},
                 {"illumination", cam.illumination},
                 {"noise", {{"enabled", cam.noise.enabled}, {"full_well_e", cam.noise.full_well_e},
                            {"read_noise_e", cam.noise.read_noise_e}, {"dark_offset_dn", cam.noise.dark_offset_dn}}}};
  const vision::EstimatorConfig& e = scene.vision.estimator;
  static const char* kModes[] = {"measured", "model", "replay"};
  const ComputeTimeConfig& ct = scene.vision.compute_time;
  nlohmann::json compute = {{"mode", kModes[static_cast<int>(ct.mode)]}};
  if (ct.mode == ComputeTimeConfig::Mode::kMeasured) compute.update({{"scale", ct.scale}, {"offset_s", ct.offset_s}});
  if (ct.mode == ComputeTimeConfig::Mode::kModel) compute["delay"] = DelayModelToJson(ct.model);
  if (ct.mode == ComputeTimeConfig::Mode::kReplay) compute["file"] = ct.replay_file;
  j["vision"] = {{"canny_low", e.canny_low}, {"canny_high", e.canny_high}, {"hough_threshold", e.hough_threshold},
                 {"roi_margin_rad", e.roi_margin_rad}, {"compute_time", compute}};
  nlohmann::json& dist = j["disturbance"];
  dist["impulses"] = nlohmann::json::array();
  for (const auto& i : scene.disturbance.impulses) dist["impulses"].push_back({{"time_s", i.time_s}, {"angular_impulse_Nms", i.angular_impulse_Nms}});
  static const char* kForce[] = {"none", "sine", "random"};
  const auto& f = scene.disturbance.force;
  if (pendulum) {
    dist["force"] = {{"type", kForce[static_cast<int>(f.kind)]}, {"amplitude_N", f.amplitude_N},
                     {"frequency_rad_s", f.frequency_rad_s}, {"phase_rad", f.phase_rad}, {"hold_s", f.hold_s}};
  }
  if (scene.disturbance.w.enabled) {
    const auto& w = scene.disturbance.w;
    dist["w"] = {{"type", "sine"}, {"amplitude", w.amplitude}, {"frequency_rad_s", w.frequency_rad_s}, {"phase_rad", w.phase_rad}};
  }
  j["simulation"] = {{"duration_s", scene.simulation.duration_s},
                     {"seed", scene.simulation.seed},
                     {"initial_state", scene.simulation.initial_state},
                     {"physics_rate_hz", scene.simulation.physics_rate_hz},
                     {"controller", scene.simulation.controller},
                     {"fall_angle_rad", scene.simulation.fall_angle_rad},
                     {"divergence_norm", scene.simulation.divergence_norm}};
  const BenchConfig& b = scene.bench;
  j["bench"] = {{"seeds", b.seeds}, {"first_seed", b.first_seed}, {"controllers", b.controllers}};
  if (!b.sweep_scales.empty()) {
    j["bench"]["sweep"] = {{"scales", b.sweep_scales}, {"actuator", b.sweep_actuator}, {"duration_s", b.sweep_duration_s}};
  }
  return j;
}

}  // namespace twin::engine
