#include "engine/plant/actuator.h"

#include <algorithm>
#include <cmath>

namespace twin::engine {

double Actuator::Step(double dt_s, double speed_mps) {
  const double target = std::clamp(command_, -config_.max_accel_mps2, config_.max_accel_mps2);
  if (config_.lag_s > 0.0) {
    // exact step of the first-order lag with the target held
    accel_ = target + (accel_ - target) * std::exp(-dt_s / config_.lag_s);
  } else {
    accel_ = target;
  }
  double a = accel_;
  // the drive does not push past its speed limit
  const double next_speed = speed_mps + a * dt_s;
  if (next_speed > config_.max_speed_mps) a = std::max(0.0, (config_.max_speed_mps - speed_mps) / dt_s);
  if (next_speed < -config_.max_speed_mps) a = std::min(0.0, (-config_.max_speed_mps - speed_mps) / dt_s);
  return a;
}

}  // namespace twin::engine
