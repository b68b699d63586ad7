// disturbance.force {type: random}: a zero-mean Gaussian force held for hold_s
#pragma once

#include <cmath>
#include <memory>

#include "engine/core/fields.h"
#include "engine/core/random.h"
#include "engine/core/tick.h"
#include "engine/plant/forces/force_process.h"

namespace twin::engine {

struct RandomForce {
  static constexpr const char* kTag = "type";
  static constexpr const char* kName = "random";
  double amplitude_N = 0.0, hold_s = 0.01;
  template <class V>
  void Fields(V& v) {
    v.Field("amplitude_N", amplitude_N, core::NonNegative(), "standard deviation, N");
    v.Field("hold_s", hold_s, core::Positive(), "the force is redrawn every hold_s, s");
  }
  std::unique_ptr<ForceProcess> Make() const;
};

// N(0, amplitude²) drawn at the first instant and again every hold_s, held between
class RandomForceProcess : public ForceProcess {
 public:
  explicit RandomForceProcess(const RandomForce& c) : c_(c) {}
  double At_N(core::Tick t_ns, core::Rng& rng) override {
    if (t_ns >= next_draw_ns_) {
      held_N_ = rng.Normal(0.0, c_.amplitude_N);
      next_draw_ns_ = t_ns + core::SecondsToTicks(c_.hold_s);
    }
    return held_N_;
  }

 private:
  RandomForce c_;
  double held_N_ = 0.0;
  core::Tick next_draw_ns_ = 0;
};

inline std::unique_ptr<ForceProcess> RandomForce::Make() const { return std::make_unique<RandomForceProcess>(*this); }

}  // namespace twin::engine
