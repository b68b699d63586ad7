#include "engine/plant/bullet_plant.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <cmath>

namespace twin::engine {

struct BulletCartPendulum::World {
  // The colliders below collide with nothing, so Bullet's pools of contact manifolds
  // and collision algorithms stay empty: one slot each instead of the default 4096,
  // which the pools' free lists write through as the world is made (6.4 MB)
  static btDefaultCollisionConstructionInfo Pools() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 1;
    info.m_defaultMaxCollisionAlgorithmPoolSize = 1;
    return info;
  }
  btDefaultCollisionConfiguration collision_config{Pools()};
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision_config};
  std::unique_ptr<btMultiBody> body;
  std::unique_ptr<btMultiBodyJointMotor> servo;
  std::unique_ptr<btMultiBodyJointMotor> pivot_coulomb, rail_coulomb;  // target speed 0
  // Bullet solves multibody constraints per simulation island, and islands are made
  // of collision objects: each link gets a small collider that collides with nothing
  btSphereShape marker{0.01};
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  ~World() {
    world.removeMultiBodyConstraint(servo.get());
    for (auto* m : {pivot_coulomb.get(), rail_coulomb.get()})
      if (m) world.removeMultiBodyConstraint(m);
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    world.removeMultiBody(body.get());
  }
};

namespace {
constexpr int kCart = 0;
constexpr int kPendulum = 1;
constexpr double kMinStepS = 1e-6;  // shorter leftovers of a split step are not stepped
}  // namespace

BulletCartPendulum::BulletCartPendulum(const BulletPlantOptions& options, const Eigen::VectorXd& x0)
    : options_(options),
      actuator_(options.actuator),
      step_ns_(core::SecondsToTicks(1.0 / options.physics_rate_hz)),
      force_rng_(options.seed, "disturbance/force"),
      force_(MakeForce(options.force)),
      world_(std::make_unique<World>()) {
  const CartPendulumParams& p = options.params;
  world_->world.setGravity(btVector3(0, static_cast<btScalar>(-p.gravity_mps2), 0));
  auto body = std::make_unique<btMultiBody>(2, 0.0f, btVector3(0, 0, 0), true, false);
  // cart: a box-like mass on the prismatic joint
  const btScalar M = static_cast<btScalar>(p.cart_mass_kg());
  body->setupPrismatic(kCart, M, btVector3(M * 0.01f, M * 0.01f, M * 0.01f), -1, btQuaternion::getIdentity(),
                       btVector3(1, 0, 0), btVector3(0, 0, 0), btVector3(0, 0, 0), true);
  // pendulum: the rod of the rig description, COM at l above the pivot when upright,
  // J about the pivot (engine/rig/bodies.h); m r²/2 about its own axis
  const double I_com = p.inertia_pivot_kgm2() - p.pendulum_mass_kg() * p.com_length_m() * p.com_length_m();
  const btScalar Ic = static_cast<btScalar>(std::max(I_com, 1e-9));
  const double r = p.rig_bodies.rod.diameter_m / 2;
  const btScalar I_axis = static_cast<btScalar>(p.pendulum_mass_kg() * r * r / 2);
  body->setupRevolute(kPendulum, static_cast<btScalar>(p.pendulum_mass_kg()), btVector3(Ic, I_axis, Ic), kCart,
                      btQuaternion::getIdentity(), btVector3(0, 0, 1), btVector3(0, 0, 0),
                      btVector3(0, static_cast<btScalar>(p.com_length_m()), 0), true);
  body->finalizeMultiDof();
  body->setLinearDamping(0);
  body->setAngularDamping(0);
  body->setCanSleep(false);
  body->setHasSelfCollision(false);
  body->setMaxCoordinateVelocity(1000.0f);
  body->setJointPos(kCart, static_cast<btScalar>(x0(0)));
  body->setJointPos(kPendulum, static_cast<btScalar>(x0(1)));
  body->setJointVel(kCart, static_cast<btScalar>(x0(2)));
  body->setJointVel(kPendulum, static_cast<btScalar>(x0(3)));
  world_->world.addMultiBody(body.get());
  for (int link : {kCart, kPendulum}) {
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body.get(), link);
    collider->setCollisionShape(&world_->marker);
    world_->world.addCollisionObject(collider.get(), 0, 0);
    body->getLink(link).m_collider = collider.get();
    world_->colliders.push_back(std::move(collider));
  }
  world_->servo = std::make_unique<btMultiBodyJointMotor>(body.get(), kCart, 0, static_cast<btScalar>(x0(2)), 1e4f);
  world_->world.addMultiBodyConstraint(world_->servo.get());
  if (p.pivot_coulomb_Nm > 0) {
    world_->pivot_coulomb = std::make_unique<btMultiBodyJointMotor>(body.get(), kPendulum, 0, 0, 0);
    world_->world.addMultiBodyConstraint(world_->pivot_coulomb.get());
  }
  if (p.rail_coulomb_N > 0) {
    world_->rail_coulomb = std::make_unique<btMultiBodyJointMotor>(body.get(), kCart, 0, 0, 0);
    world_->world.addMultiBodyConstraint(world_->rail_coulomb.get());
  }
  world_->body = std::move(body);
}

int BulletVersion() { return BT_BULLET_VERSION; }

BulletCartPendulum::~BulletCartPendulum() = default;

Eigen::VectorXd BulletCartPendulum::State() const {
  const btMultiBody& b = *world_->body;
  Eigen::VectorXd x(4);
  x << b.getJointPos(kCart), b.getJointPos(kPendulum), b.getJointVel(kCart), b.getJointVel(kPendulum);
  return x;
}

rig::Pose BulletCartPendulum::Pose() const {
  const btMultiBody& b = *world_->body;
  return {b.getJointPos(kCart), b.getJointPos(kPendulum)};
}

rig::Pose BulletCartPendulum::ExtrapolatedPose(double dt_s) const {
  const btMultiBody& b = *world_->body;
  return {b.getJointPos(kCart) + b.getJointVel(kCart) * dt_s,
          b.getJointPos(kPendulum) + b.getJointVel(kPendulum) * dt_s};
}

double BulletCartPendulum::PendulumEnergy() const {
  const btMultiBody& b = *world_->body;
  const CartPendulumParams& p = options_.params;
  const double th = b.getJointPos(kPendulum), w = b.getJointVel(kPendulum);
  return 0.5 * p.inertia_pivot_kgm2() * w * w + p.pendulum_mass_kg() * p.gravity_mps2 * p.com_length_m() * std::cos(th);
}

void BulletCartPendulum::ApplyPendulumImpulse(double angular_impulse_Nms) {
  btMultiBody& b = *world_->body;
  b.setJointVel(kPendulum, static_cast<btScalar>(b.getJointVel(kPendulum) +
                                                 angular_impulse_Nms / options_.params.inertia_pivot_kgm2()));
}

void BulletCartPendulum::Step(Tick dt_ns) {
  btMultiBody& b = *world_->body;
  const double dt = core::TicksToSeconds(dt_ns);
  const double v = b.getJointVel(kCart);
  const double a = actuator_.Step(dt, v);
  world_->servo->setVelocityTarget(static_cast<btScalar>(v + a * dt));
  if (options_.actuator.max_force_N)
    world_->servo->setMaxAppliedImpulse(static_cast<btScalar>(*options_.actuator.max_force_N * dt));
  const CartPendulumParams& p = options_.params;
  if (p.pivot_friction_Nms_per_rad > 0)
    b.addJointTorque(kPendulum, static_cast<btScalar>(-p.pivot_friction_Nms_per_rad * b.getJointVel(kPendulum)));
  if (p.rail_viscous_Ns_per_m > 0)
    b.addJointTorque(kCart, static_cast<btScalar>(-p.rail_viscous_Ns_per_m * b.getJointVel(kCart)));
  if (world_->pivot_coulomb)
    world_->pivot_coulomb->setMaxAppliedImpulse(static_cast<btScalar>(p.pivot_coulomb_Nm * dt));
  if (world_->rail_coulomb) world_->rail_coulomb->setMaxAppliedImpulse(static_cast<btScalar>(p.rail_coulomb_N * dt));
  const double f = force_ ? force_->At_N(now_, force_rng_) : 0.0;
  if (f != 0.0) b.addLinkForce(kPendulum, btVector3(static_cast<btScalar>(f), 0, 0));
  world_->world.stepSimulation(static_cast<btScalar>(dt), 0);
}

void BulletCartPendulum::AdvanceTo(Tick t_ns) {
  while (now_ < t_ns && status_ == RunStatus::kOk) {
    const Tick grid_next = (now_ / step_ns_ + 1) * step_ns_;
    const Tick next = std::min(t_ns, grid_next);
    if (core::TicksToSeconds(next - now_) >= kMinStepS) Step(next - now_);
    now_ = next;
    const btMultiBody& b = *world_->body;
    const double alpha = b.getJointPos(kCart), theta = b.getJointPos(kPendulum);
    if (!std::isfinite(alpha) || !std::isfinite(theta) || !std::isfinite(b.getJointVel(kCart)) ||
        !std::isfinite(b.getJointVel(kPendulum))) {
      status_ = RunStatus::kDiverged;
    } else if (std::abs(alpha) > options_.params.rail_half_length_m) {
      status_ = RunStatus::kRailLimit;
    } else if (std::abs(theta) > options_.fall_angle_rad) {
      status_ = RunStatus::kFell;
    }
    if (status_ != RunStatus::kOk) status_time_ = now_;
  }
  if (status_ != RunStatus::kOk) now_ = std::max(now_, t_ns);
}

std::unique_ptr<Plant> CartPendulumParams::Make(const ActuatorConfig& actuator, const DisturbanceConfig& disturbance,
                                                const PlantRunOptions& options) const {
  BulletPlantOptions o;
  o.params = *this;
  o.actuator = actuator;
  o.force = disturbance.force;
  o.physics_rate_hz = options.physics_rate_hz;
  o.fall_angle_rad = options.fall_angle_rad;
  o.seed = options.seed;
  return std::make_unique<BulletCartPendulum>(o, options.x0);
}

}  // namespace twin::engine
