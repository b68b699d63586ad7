// The NIPVSS cart-pendulum in Bullet: a btMultiBody on a fixed base with a prismatic
// cart joint along the rail (+x) and a revolute pendulum joint about +z, so that
// x = [α, θ, α', θ'] has the sign convention of (90): θ = 0 upright, a positive cart
// acceleration gives a positive θ''. Table I's m, l and J about the pivot set the
// pendulum link (COM at l, inertia J - m l² about the COM). Bullet's default link
// damping is set to 0.
//
// The servo drive is a velocity motor on the cart joint: each physics step asks for
// the cart speed v + a·dt, where a comes from the Actuator (lag and limits), so the
// cart follows the commanded acceleration, with at most actuator.max_force_N (its
// impulse bound per step is F·dt; without the key, 10⁴ N s per step: stiff). Fixed
// physics step (1 kHz by default); an event between grid points splits the step there.
// Friction, each applied before every step as Bullet clears forces:
//   pivot   viscous  τ = -b_p θ'              (pivot_friction_Nms_per_rad)
//           Coulomb  |τ| ≤ T_c, opposing θ'  (pivot_coulomb_Nm)
//   rail    viscous  F = -b_r α'              (rail_viscous_Ns_per_m)
//           Coulomb  |F| ≤ F_c, opposing α'  (rail_coulomb_N)
// Coulomb friction is a joint motor with target velocity 0 and impulse bound T_c·dt
// (F_c·dt): it sticks while the other torques stay below T_c and slides at ∓T_c
// otherwise, without the chatter of -T_c·sign(θ') at θ' ≈ 0. On the rail the servo
// overrides it unless max_force_N limits the drive: a stiff servo rejects rail friction.
#pragma once

#include <cstdint>
#include <memory>

#include <optional>
#include <string>

#include "control/design.h"
#include "engine/rig/bodies.h"
#include "engine/core/fields.h"
#include "engine/core/random.h"
#include "engine/plant/actuator.h"
#include "engine/plant/disturbance.h"
#include "engine/plant/plant.h"

class btMultiBody;
class btMultiBodyDynamicsWorld;
class btMultiBodyJointMotor;

namespace twin::engine {

// A rig description file (engine/rig/bodies.h), read by the scene layer.
struct BodiesFile {
  std::string file;
  template <class V>
  void Fields(V& v) {
    v.Path("file", file, "a rig description (assets/rig/*.yaml), relative to the scene's folder");
  }
};

// The NIPVSS cart-pendulum (Table I) and the rig around it. The pendulum's m, l and
// J are those of the rod the rig description gives (engine/rig/bodies.h).
struct CartPendulumParams {
  static constexpr const char* kTag = "type";
  static constexpr const char* kName = "cart_pendulum";
  std::optional<BodiesFile> bodies;         // absent: rig::Bodies' defaults (the NIPVSS rig)
  rig::Bodies rig_bodies;             // the bodies read from `bodies` (not a key)
  double gravity_mps2 = 9.81;               // g
  double rail_half_length_m = 0.5;          // travel is [-half, +half]
  double pivot_friction_Nms_per_rad = 0.0;  // viscous, at the revolute joint
  double pivot_coulomb_Nm = 0.0;            // Coulomb, at the revolute joint
  double rail_viscous_Ns_per_m = 0.0;       // viscous, on the rail
  double rail_coulomb_N = 0.0;              // Coulomb, on the rail
  // the predictor and the baseline are designed on (90) with these factors on lmg/J and
  // ml/J (design-model error; the plant keeps the bodies' values; a baseline with its
  // own model has the factors applied to that model)
  double design_lmg_over_J_factor = 1.0, design_ml_over_J_factor = 1.0;

  template <class V>
  void Fields(V& v) {
    v.Field("bodies", bodies, "the rig's bodies: masses, sizes, reflectances (default: the NIPVSS rig's)");
    v.Field("gravity_mps2", gravity_mps2, core::Positive(), "g, m/s²");
    v.Field("rail_half_length_m", rail_half_length_m, core::Range{0.0, 100.0, true, false},
            "the cart travels in [-half, +half], m (a rail in a room: at most 100 m)");
    v.Field("pivot_friction_Nms_per_rad", pivot_friction_Nms_per_rad, core::NonNegative(),
            "viscous friction at the pivot, N m s/rad");
    v.Field("pivot_coulomb_Nm", pivot_coulomb_Nm, core::NonNegative(), "Coulomb friction torque at the pivot, N m");
    v.Field("rail_viscous_Ns_per_m", rail_viscous_Ns_per_m, core::NonNegative(), "viscous friction on the rail, N s/m");
    v.Field("rail_coulomb_N", rail_coulomb_N, core::NonNegative(), "Coulomb friction force on the rail, N");
    v.Field("design_lmg_over_J_factor", design_lmg_over_J_factor, core::Between(0.1, 10),
            "the controllers' design models (predictor's and baseline's): lmg/J × this (model error)");
    v.Field("design_ml_over_J_factor", design_ml_over_J_factor, core::Between(0.1, 10),
            "the controllers' design models: ml/J × this (model error)");
  }
  double pendulum_mass_kg() const { return rig_bodies.rod.mass_kg; }                 // m
  double com_length_m() const { return rig_bodies.rod.com_length_m(); }              // l
  double inertia_pivot_kgm2() const { return rig_bodies.rod.inertia_pivot_kgm2(); }  // J
  double cart_mass_kg() const { return rig_bodies.cart.mass_kg; }
  // (90): x = [α, θ, α', θ'], θ'' = (lmg/J) θ + (ml/J) u, u the cart acceleration
  control::PlantModel Linearized() const {
    return control::CartPendulumModel(com_length_m() * pendulum_mass_kg() * gravity_mps2 / inertia_pivot_kgm2(),
                                      pendulum_mass_kg() * com_length_m() / inertia_pivot_kgm2());
  }
  // the model the controllers are designed on: (90) with the design-model error
  control::PlantModel DesignModel() const {
    return control::CartPendulumModel(
        design_lmg_over_J_factor * com_length_m() * pendulum_mass_kg() * gravity_mps2 / inertia_pivot_kgm2(),
        design_ml_over_J_factor * pendulum_mass_kg() * com_length_m() / inertia_pivot_kgm2());
  }
  // the Bullet cart-pendulum below
  std::unique_ptr<Plant> Make(const ActuatorConfig& actuator, const DisturbanceConfig& disturbance,
                              const PlantRunOptions& options) const;
};

struct BulletPlantOptions {
  CartPendulumParams params;
  ActuatorConfig actuator;
  ForceConfig force;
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
  rig::Pose Pose() const override;
  rig::Pose ExtrapolatedPose(double dt_s) const override;
  void ApplyPendulumImpulse(double angular_impulse_Nms) override;

  // mechanical energy of the pendulum in the cart frame, J (for tests)
  double PendulumEnergy() const;

 private:
  void Step(Tick dt_ns);

  BulletPlantOptions options_;
  Actuator actuator_;
  Tick step_ns_;
  Tick now_ = 0;
  RunStatus status_ = RunStatus::kOk;
  Tick status_time_ = 0;
  core::Rng force_rng_;
  std::unique_ptr<ForceProcess> force_;  // null: none

  struct World;
  std::unique_ptr<World> world_;
};

}  // namespace twin::engine
