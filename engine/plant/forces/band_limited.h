// disturbance.force {type: band_limited}: a first-order Gauss–Markov force
#pragma once

#include <cmath>
#include <memory>

#include "engine/core/fields.h"
#include "engine/core/random.h"
#include "engine/core/tick.h"
#include "engine/plant/forces/force_process.h"

namespace twin::engine {

struct BandLimitedForce {
  static constexpr const char* kTag = "type";
  static constexpr const char* kName = "band_limited";
  double amplitude_N = 0.0, bandwidth_hz = 5.0;
  template <class V>
  void Fields(V& v) {
    v.Field("amplitude_N", amplitude_N, core::NonNegative(), "standard deviation, N");
    v.Field("bandwidth_hz", bandwidth_hz, core::Between(1e-3, 1e5), "corner frequency of its spectrum, Hz");
  }
  std::unique_ptr<ForceProcess> Make() const;
};

// The band_limited force's process at non-decreasing times; the first value is drawn
// from its stationary distribution N(0, amplitude²).
class GaussMarkovForce : public ForceProcess {
 public:
  explicit GaussMarkovForce(const BandLimitedForce& config) : config_(config) {}
  double At_N(core::Tick t_ns, core::Rng& rng) override {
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

inline std::unique_ptr<ForceProcess> BandLimitedForce::Make() const { return std::make_unique<GaussMarkovForce>(*this); }

}  // namespace twin::engine
