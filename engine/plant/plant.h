// The plant behind the loop: a state x in the coordinates of the design model,
// an input u held between changes (the zero-order hold of (2)), and time advanced by
// the event loop. Implementations: the Bullet cart-pendulum and the exact LTI plant,
// registered in plants.h; each kind's configuration makes its plant (Make) and names
// the model the controllers are designed on (DesignModel).
//
// A plant with a pendulum on a cart also offers the CartPendulumBodies interface:
// the bodies' poses that the camera films, and impulses on the pendulum. The loop
// asks for it (Bodies()) only where a scene needs it (vision, video, impulses),
// which the scene loader has checked.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>

#include "engine/core/tick.h"
#include "engine/rig/bodies.h"
#include "engine/rig/pose.h"

namespace twin::engine {

using core::Tick;

// kInterrupted: the run was stopped by a signal (SIGINT, SIGTERM) before its end;
// kControllerLost: a remote controller (`twin serve`) fell silent or left
enum class RunStatus { kOk, kFell, kRailLimit, kDiverged, kInterrupted, kControllerLost };
const char* ToString(RunStatus s);

// what a run asks of any plant, beside its own configuration
struct PlantRunOptions {
  Eigen::VectorXd x0;               // x(0)
  double physics_rate_hz = 1000.0;  // simulated plants
  double fall_angle_rad = 0.8;      // cart-pendulum: |θ| beyond this is `fell`
  double divergence_norm = 1e6;     // LTI: ‖x‖ beyond this is `diverged`
  std::uint64_t seed = 1;           // the disturbance streams
};

class CartPendulumBodies {
 public:
  virtual ~CartPendulumBodies() = default;
  // the bodies' poses for rendering (vision sees this, never the physics world)
  virtual rig::Pose Pose() const = 0;
  // the pose dt_s from now, extrapolated with today's velocities (frames for people
  // that must not add plant events)
  virtual rig::Pose ExtrapolatedPose(double dt_s) const = 0;
  // an angular impulse on the pendulum (N m s)
  virtual void ApplyPendulumImpulse(double angular_impulse_Nms) = 0;
};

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
  // null for a plant without a pendulum on a cart
  virtual CartPendulumBodies* Bodies() { return nullptr; }
};

}  // namespace twin::engine
