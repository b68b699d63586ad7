// The plant behind the loop: a state x in the coordinates of the design model,
// an input u held between changes (the zero-order hold of (2)), and time advanced by
// the event loop. Implementations: the Bullet cart-pendulum and the exact LTI plant.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "network/tick.h"
#include "vision/bench_pose.h"

namespace twin::engine {

using network::Tick;

enum class RunStatus { kOk, kFell, kRailLimit, kDiverged };
const char* ToString(RunStatus s);

class Plant {
 public:
  virtual ~Plant() = default;
  virtual Eigen::VectorXd State() const = 0;
  virtual void SetInput(const Eigen::VectorXd& u) = 0;
  // advances from now() to t_ns (t_ns ≥ now()) with the current input held
  virtual void AdvanceTo(Tick t_ns) = 0;
  virtual Tick now() const = 0;
  // kOk until the plant leaves its valid range; then the first failure and its time
  virtual RunStatus status() const = 0;
  virtual Tick status_time() const = 0;
  // the bodies' poses for rendering (vision sees this, never the physics world)
  virtual vision::BenchPose Pose() const = 0;
  // an angular impulse on the pendulum (N m s); ignored by plants without one
  virtual void ApplyPendulumImpulse(double angular_impulse_Nms) = 0;
};

}  // namespace twin::engine
