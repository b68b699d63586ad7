// A scene: everything one run of the twin needs, read strictly from YAML
// (see scene_yaml.h for the error format). Plain structs with defaults; LoadScene
// checks ranges where it reads them and runs the control design once, so a scene
// that loads is a scene that can be designed and run.
//
// Sections: plant, sampling, controller, baseline, analysis, network, actuator,
// sensing, camera, vision, disturbance, simulation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/design.h"
#include "engine/scene/scene_network.h"
#include "engine/scene/scene_yaml.h"
#include "vision/camera_model.h"
#include "vision/estimator.h"

namespace twin::engine {

// The NIPVSS cart-pendulum (Table I) and the bench around it.
struct CartPendulumParams {
  double pendulum_mass_kg = 0.109;         // m
  double com_length_m = 0.25;              // l, pivot to centre of mass
  double inertia_pivot_kgm2 = 0.009083;    // J, about the pivot
  double gravity_mps2 = 9.81;              // g
  double cart_mass_kg = 1.0;               // not in Table I; the servo hides it
  double rail_half_length_m = 0.5;         // travel is [-half, +half]
  double pivot_friction_Nms_per_rad = 0.0;  // viscous, at the revolute joint

  // (90): x = [α, θ, α', θ'], θ'' = (lmg/J) θ + (ml/J) u, u the cart acceleration
  control::PlantModel Linearized() const;
};

struct PlantConfig {
  enum class Kind { kCartPendulum, kLti };
  Kind kind = Kind::kCartPendulum;
  CartPendulumParams pendulum;
  control::PlantModel lti;  // for Kind::kLti: x' = A x + B u + D w
  const control::PlantModel& Model() const { return kind == Kind::kLti ? lti : linearized; }
  control::PlantModel linearized;  // filled by LoadScene for the cart-pendulum
};

// w(t) = amplitude ⊙ sin(ω t + φ) through D of (73)/(84); LTI plants only
struct SineDisturbanceConfig {
  bool enabled = false;
  std::vector<double> amplitude;  // one per column of D (a single value is used for all)
  double frequency_rad_s = 0.0;
  double phase_rad = 0.0;
};

// a horizontal force on the pendulum's centre of mass; cart-pendulum only
struct ForceDisturbanceConfig {
  enum class Kind { kNone, kSine, kRandom };
  Kind kind = Kind::kNone;
  double amplitude_N = 0.0;  // sine amplitude, or the standard deviation of the random force
  double frequency_rad_s = 0.0;
  double phase_rad = 0.0;
  double hold_s = 0.01;  // the random force is redrawn every hold_s
};

struct ImpulseConfig {
  double time_s = 0.0;
  double angular_impulse_Nms = 0.0;  // on the pendulum
};

struct DisturbanceConfig {
  std::vector<ImpulseConfig> impulses;
  ForceDisturbanceConfig force;
  SineDisturbanceConfig w;
};

// How the sensor at s_k obtains x(s_k) and how long it takes before transmission.
struct SensingConfig {
  enum class Source { kGroundTruth, kVision };
  Source source = Source::kGroundTruth;
  network::DelayModelConfig processing_delay;  // ground truth: the processing D(t) it stands for
  std::vector<double> noise_std;               // ground truth: added Gaussian noise per state
};

// The vision pipeline's compute time, which becomes part of τsc.
struct ComputeTimeConfig {
  enum class Mode { kMeasured, kModel, kReplay };
  Mode mode = Mode::kMeasured;
  // measured: offset_s + scale × the steady-clock time (emulates slower hardware)
  double scale = 1.0;
  double offset_s = 0.0;
  network::DelayModelConfig model;   // model: drawn per frame (deterministic)
  std::shared_ptr<const network::Trace> replay;  // replay: per-frame times recorded by a measured run
  std::string replay_file;                       // replay: the file they came from (absolute)
};

struct VisionConfig {
  vision::EstimatorConfig estimator;
  vision::BenchGeometry geometry;
  ComputeTimeConfig compute_time;
};

// The cart's servo drive (see plant/actuator.h).
struct ActuatorConfig {
  double lag_s = 0.0;              // 0: the cart follows u at once
  double max_accel_mps2 = 30.0;    // |a| limit
  double max_speed_mps = 3.0;      // |α'| limit
};

// `twin bench` (see bench.h)
struct BenchConfig {
  int seeds = 10;
  std::uint64_t first_seed = 1;
  std::vector<std::string> controllers;  // names of control/controller.h; default: all the scene can run
  std::vector<double> sweep_scales;  // empty: no sweep
  bool sweep_actuator = false;       // scale τca as well
  double sweep_duration_s = 10.0;
};

struct SimulationConfig {
  double duration_s = 30.0;
  std::uint64_t seed = 1;
  std::vector<double> initial_state;  // x(0), size n; zeros when absent
  double physics_rate_hz = 1000.0;
  std::string controller = "predictor";  // a name of control/controller.h
  double fall_angle_rad = 0.8;     // cart-pendulum: |θ| beyond this ends the run as `fell`
  double divergence_norm = 1e6;    // LTI: ‖x‖ beyond this ends the run as `diverged`
};

struct Scene {
  std::string file;
  PlantConfig plant;
  control::DesignSpec design;  // plant model, sampling, controller, baseline, analysis
  NetworkConfig network;
  ActuatorConfig actuator;
  SensingConfig sensing;
  vision::CameraConfig camera;
  VisionConfig vision;
  DisturbanceConfig disturbance;
  SimulationConfig simulation;
  BenchConfig bench;
};

// Throws SceneError naming file:line:col and the key path.
Scene LoadScene(const std::string& file, const std::vector<std::string>& overrides = {});

// The resolved configuration (defaults filled in), as `twin validate` prints it; it
// loads back as a scene with the same configuration.
nlohmann::json SceneToJson(const Scene& scene);

// a matrix as a list of rows
nlohmann::json MatrixToJson(const Eigen::MatrixXd& M);

}  // namespace twin::engine
