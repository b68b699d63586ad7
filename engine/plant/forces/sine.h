// disturbance.force {type: sine}: amplitude sin(ω t + φ)
#pragma once

#include <cmath>
#include <memory>

#include "engine/core/fields.h"
#include "engine/core/random.h"
#include "engine/core/tick.h"
#include "engine/plant/forces/force_process.h"

namespace twin::engine {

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
  std::unique_ptr<ForceProcess> Make() const;
};

// amplitude_N sin(ω t + φ)
class SineForceProcess : public ForceProcess {
 public:
  explicit SineForceProcess(const SineForce& c) : c_(c) {}
  double At_N(core::Tick t_ns, core::Rng&) override {
    return c_.amplitude_N * std::sin(c_.frequency_rad_s * core::TicksToSeconds(t_ns) + c_.phase_rad);
  }

 private:
  SineForce c_;
};

inline std::unique_ptr<ForceProcess> SineForce::Make() const { return std::make_unique<SineForceProcess>(*this); }

}  // namespace twin::engine
