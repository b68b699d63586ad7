// A scene: everything one run of the twin needs, read strictly from YAML
// (see scene_yaml.h for the error format). Plain structs with defaults; LoadScene
// checks ranges where it reads them and runs the control design once, so a scene
// that loads is a scene that can be designed and run.
//
// Sections: plant, sampling, controller, baseline, analysis, network, simulation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/design.h"
#include "engine/scene_network.h"
#include "engine/scene_yaml.h"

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

struct SimulationConfig {
  double duration_s = 30.0;
  std::uint64_t seed = 1;
  std::vector<double> initial_state;  // x(0), size n; zeros when absent
  double physics_rate_hz = 1000.0;
};

struct Scene {
  std::string file;
  PlantConfig plant;
  control::DesignSpec design;  // plant model, sampling, controller, baseline, analysis
  NetworkConfig network;
  SimulationConfig simulation;
};

// Throws SceneError naming file:line:col and the key path.
Scene LoadScene(const std::string& file, const std::vector<std::string>& overrides = {});

// The resolved configuration (defaults filled in), as `twin validate` prints it.
nlohmann::json SceneToJson(const Scene& scene);

}  // namespace twin::engine
