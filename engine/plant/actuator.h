// The cart's servo drive. The controller commands a cart acceleration u (m/s², the
// input of (90)); the drive makes the cart follow it, optionally through a
// first-order lag a' = (u - a) / lag_s, with limits on acceleration and speed.
// Stepped once per physics step: Step(dt) returns the acceleration for that step.
#pragma once

#include <optional>

#include "engine/core/fields.h"

namespace twin::engine {

struct ActuatorConfig {
  double lag_s = 0.0;                 // 0: the cart follows u at once
  double max_accel_mps2 = 30.0;       // |a| limit
  double max_speed_mps = 3.0;         // |α'| limit
  std::optional<double> max_force_N;  // the drive's force limit (Bullet plant); none: stiff

  template <class V>
  void Fields(V& v) {
    v.Field("lag_s", lag_s, core::NonNegative(), "first-order lag of the drive, s (0: the cart follows u at once)");
    v.Field("max_accel_mps2", max_accel_mps2, core::Positive(), "acceleration limit, m/s²");
    v.Field("max_speed_mps", max_speed_mps, core::Positive(), "cart speed limit, m/s");
    v.Field("max_force_N", max_force_N, core::NonNegative(),
            "the drive's force limit on the cart, N (absent: a stiff servo)");
  }
};

class Actuator {
 public:
  explicit Actuator(const ActuatorConfig& config) : config_(config) {}
  void Command(double u_mps2) { command_ = u_mps2; }
  double command() const { return command_; }
  // acceleration applied over the next dt_s, given the cart speed now
  double Step(double dt_s, double speed_mps);

 private:
  ActuatorConfig config_;
  double command_ = 0.0;
  double accel_ = 0.0;
};

}  // namespace twin::engine
