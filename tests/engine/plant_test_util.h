// Helpers of the Bullet plant's tests: a state x = [α, θ, α', θ'] and options that let
// the pendulum swing freely (no fall angle, a long rail).
#pragma once

#include "engine/plant/bullet_plant.h"

namespace twin::testing {

inline Eigen::VectorXd State(double alpha, double theta, double alpha_dot, double theta_dot) {
  Eigen::VectorXd x(4);
  x << alpha, theta, alpha_dot, theta_dot;
  return x;
}

inline engine::BulletPlantOptions SwingOptions() {
  engine::BulletPlantOptions o;
  o.fall_angle_rad = 100;
  o.params.rail_half_length_m = 100;
  return o;
}

}  // namespace twin::testing
