// The NIPVSS cart-pendulum in Bullet: a btMultiBody on a fixed base with a prismatic
// cart joint along the rail (+x) and a revolute pendulum joint about +z, so that
// x = [α, θ, α', θ'] has the sign convention of (90): θ = 0 upright, a positive cart
// acceleration gives a positive θ''. Table I's m, l and J about the pivot set the
// pendulum link (COM at l, inertia J - m l² about the COM). Bullet's default link
// damping is set to 0.
//
// The servo drive is a velocity motor on the cart joint: each physics step asks for
// the cart speed v + a·dt, where a comes from the Actuator (lag and limits), so the
// cart follows the commanded acceleration. Fixed physics step (1 kHz by default);
// an event between grid points splits the step there. Forces on the pendulum
// (friction, disturbances) are applied before every step, as Bullet clears them.
#pragma once

#include <cstdint>
#include <memory>

#include "engine/plant/actuator.h"
#include "engine/plant/plant.h"
#include "engine/scene/scene.h"
#include "engine/core/random.h"

class btMultiBody;
class btMultiBodyDynamicsWorld;
class btMultiBodyJointMotor;

namespace twin::engine {

struct BulletPlantOptions {
  CartPendulumParams params;
  ActuatorConfig actuator;
  ForceDisturbanceConfig force;
  double physics_rate_hz = 1000.0;
  double fall_angle_rad = 0.8;  // |θ| beyond this: fell
  std::uint64_t seed = 1;
};

// Bullet's version number (e.g. 324 for 3.24), for reports.
int BulletVersion();

class BulletCartPendulum : public Plant, public CartPendulumBodies {
 public:
  BulletCartPendulum(const BulletPlantOptions& options, const Eigen::VectorXd& x0);
  ~BulletCartPendulum() override;

  Eigen::VectorXd State() const override;
  void SetInput(const Eigen::VectorXd& u) override { actuator_.Command(u(0)); }
  void AdvanceTo(Tick t_ns) override;
  Tick now() const override { return now_; }
  RunStatus status() const override { return status_; }
  Tick status_time() const override { return status_time_; }
  CartPendulumBodies* Bodies() override { return this; }
  vision::BenchPose Pose() const override;
  vision::BenchPose ExtrapolatedPose(double dt_s) const override;
  void ApplyPendulumImpulse(double angular_impulse_Nms) override;

  // mechanical energy of the pendulum in the cart frame, J (for tests)
  double PendulumEnergy() const;

 private:
  void Step(Tick dt_ns);
  double DisturbanceForce(double t_s);

  BulletPlantOptions options_;
  Actuator actuator_;
  Tick step_ns_;
  Tick now_ = 0;
  RunStatus status_ = RunStatus::kOk;
  Tick status_time_ = 0;
  core::Rng force_rng_;
  double held_force_N_ = 0.0;
  Tick next_force_draw_ = 0;

  struct World;
  std::unique_ptr<World> world_;
};

}  // namespace twin::engine
