// The cart's servo drive. The controller commands a cart acceleration u (m/s², the
// input of (90)); the drive makes the cart follow it, optionally through a
// first-order lag a' = (u - a) / lag_s, with limits on acceleration and speed.
// Stepped once per physics step: Step(dt) returns the acceleration for that step.
#pragma once

#include "engine/scene/scene.h"

namespace twin::engine {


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
