// Disturbances acting on the plant:
//   impulses   angular impulses on the pendulum at given times (cart-pendulum)
//   force      a horizontal force on the pendulum's centre of mass (cart-pendulum):
//              none, sine (amplitude sin(ω t + φ)), or random (zero-mean Gaussian
//              with standard deviation amplitude_N, redrawn every hold_s from the
//              stream "disturbance/force"), or band_limited (a first-order Gauss-Markov
//              process: zero mean, standard deviation amplitude_N, power spectrum
//              ∝ 1 / (1 + (f / bandwidth_hz)²), autocorrelation e^{-2π bandwidth_hz |τ|};
//              stepped exactly, f ← a f + amplitude_N √(1 - a²) ξ with a = e^{-2π B h})
//   w          w(t) = amplitude ⊙ sin(ω t + φ) through D of (73), as (84)'s 0.2 sin 2t
//              (LTI plants)
// Adding a force kind: its file in forces/ (its fields, its checks, its Make and its
// ForceProcess) and its type in ForceConfig below.
#pragma once

#include <cmath>
#include <optional>
#include <variant>
#include <vector>

#include "engine/core/fields.h"
#include "engine/core/random.h"
#include "engine/core/tick.h"
#include "engine/plant/forces/band_limited.h"
#include "engine/plant/forces/none.h"
#include "engine/plant/forces/random.h"
#include "engine/plant/forces/sine.h"

namespace twin::engine {

struct ImpulseConfig {
  double time_s = 0.0;
  double angular_impulse_Nms = 0.0;  // on the pendulum

  template <class V>
  void Fields(V& v) {
    v.Required("time_s", time_s, core::NonNegative(), "when, s");
    v.Required("angular_impulse_Nms", angular_impulse_Nms, core::Any(), "angular impulse on the pendulum, N m s");
  }
};





using ForceConfig = std::variant<NoForce, SineForce, RandomForce, BandLimitedForce>;

// the process of a force kind; null for none
inline std::unique_ptr<ForceProcess> MakeForce(const ForceConfig& config) {
  return std::visit([](const auto& f) { return f.Make(); }, config);
}


struct SineDisturbanceConfig {
  static constexpr const char* kTag = "type";
  static constexpr const char* kName = "sine";
  static constexpr bool kDefault = true;
  std::vector<double> amplitude;  // one per column of D, or one for all
  double frequency_rad_s = 0.0;
  double phase_rad = 0.0;
  template <class V>
  void Fields(V& v) {
    v.Required("amplitude", amplitude, core::Any(), "one amplitude per column of D, or one for all");
    v.Required("frequency_rad_s", frequency_rad_s, core::NonNegative(), "ω, rad/s");
    v.Field("phase_rad", phase_rad, core::Any(), "φ, rad");
  }
};

struct DisturbanceConfig {
  std::vector<ImpulseConfig> impulses;
  ForceConfig force;
  std::optional<std::variant<SineDisturbanceConfig>> w;

  template <class V>
  void Fields(V& v) {
    v.Field("impulses", impulses, "angular impulses on the pendulum");
    v.Field("force", force, "a horizontal force on the pendulum's centre of mass");
    v.Field("w", w, "w(t) through D of an LTI plant");
  }
  const SineDisturbanceConfig* sine_w() const { return w ? &std::get<SineDisturbanceConfig>(*w) : nullptr; }
};

}  // namespace twin::engine
