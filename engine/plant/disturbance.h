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
// Adding a force kind: its struct here and its type in ForceConfig; the Bullet plant
// draws it in DisturbanceForce.
#pragma once

#include <cmath>
#include <optional>
#include <variant>
#include <vector>

#include "engine/core/fields.h"
#include "engine/core/random.h"
#include "engine/core/tick.h"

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

struct NoForce {
  static constexpr const char* kTag = "type";
  static constexpr const char* kName = "none";
  template <class V>
  void Fields(V&) {}
};

struct SineForce {
  static constexpr const char* kTag = "type";
  static constexpr const char* kName = "sine";
  double amplitude_N = 0.0, frequency_rad_s = 0.0, phase_rad = 0.0;
  template <class V>
  void Fields(V& v) {
    v.Field("amplitude_N", amplitude_N, core::NonNegative(), "amplitude, N");
    v.Field("frequency_rad_s", frequency_rad_s, core::NonNegative(), "ω, rad/s");
    v.Field("phase_rad", phase_rad, core::Any(), "φ, rad");
  }
};

struct RandomForce {
  static constexpr const char* kTag = "type";
  static constexpr const char* kName = "random";
  double amplitude_N = 0.0, hold_s = 0.01;
  template <class V>
  void Fields(V& v) {
    v.Field("amplitude_N", amplitude_N, core::NonNegative(), "standard deviation, N");
    v.Field("hold_s", hold_s, core::Positive(), "the force is redrawn every hold_s, s");
  }
};

struct BandLimitedForce {
  static constexpr const char* kTag = "type";
  static constexpr const char* kName = "band_limited";
  double amplitude_N = 0.0, bandwidth_hz = 5.0;
  template <class V>
  void Fields(V& v) {
    v.Field("amplitude_N", amplitude_N, core::NonNegative(), "standard deviation, N");
    v.Field("bandwidth_hz", bandwidth_hz, core::Between(1e-3, 1e5), "corner frequency of its spectrum, Hz");
  }
};

using ForceConfig = std::variant<NoForce, SineForce, RandomForce, BandLimitedForce>;

// The band_limited force's process at non-decreasing times; the first value is drawn
// from its stationary distribution N(0, amplitude²).
class GaussMarkovForce {
 public:
  explicit GaussMarkovForce(const BandLimitedForce& config) : config_(config) {}
  double At(core::Tick t_ns, core::Rng& rng) {
    if (!started_) {
      f_N_ = rng.Normal(0.0, config_.amplitude_N);
      started_ = true;
    } else if (t_ns > t_ns_) {
      const double a = std::exp(-2 * M_PI * config_.bandwidth_hz * core::TicksToSeconds(t_ns - t_ns_));
      f_N_ = a * f_N_ + config_.amplitude_N * std::sqrt(1 - a * a) * rng.Normal(0.0, 1.0);
    }
    t_ns_ = t_ns;
    return f_N_;
  }

 private:
  BandLimitedForce config_;
  bool started_ = false;
  core::Tick t_ns_ = 0;
  double f_N_ = 0.0;
};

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
