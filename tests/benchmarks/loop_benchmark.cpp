// The ground-truth closed loop against Bullet alone (Google Benchmark; not part of
// ctest): one simulated second of scenes/bench_nipvss_fast.yaml at 1 kHz physics,
//   BM_BulletAlone        the same two-joint btMultiBody (prismatic cart, revolute rod,
//                         the cart's velocity motor) stepped 1000 times by
//                         btMultiBodyDynamicsWorld, nothing else
//   BM_Plant              BulletCartPendulum (that body, its actuator, disturbance and
//                         status checks) advanced in 1 ms steps
//   BM_GroundTruthLoop/D  the whole closed loop over D simulated seconds: plant,
//                         network, sensing, controller, metrics, the samples streamed
//                         and dropped as `twin run` streams them (RunClosedLoop, with
//                         its set-up: the design and the plant; D = 10 spreads it)
// Their ratio (the loop's time divided by D) is the loop's overhead over the physics. Run:
//   ./build/tests/twin_benchmarks --benchmark_filter='Bullet|Plant|GroundTruth' --benchmark_repetitions=5
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <benchmark/benchmark.h>
#include <btBulletDynamicsCommon.h>

#include <memory>

#include "engine/loop/closed_loop.h"
#include "engine/plant/bullet_plant.h"
#include "engine/scene/scene.h"

namespace {

using namespace twin;

engine::Scene GroundTruthFor(double duration_s) {
  engine::Scene s = engine::LoadScene(TWIN_SOURCE_DIR "/scenes/bench_nipvss_fast.yaml");
  s.simulation.duration_s = duration_s;
  return s;
}

const engine::Scene& GroundTruth() {
  static const engine::Scene scene = GroundTruthFor(1.0);
  return scene;
}

void BM_BulletAlone(benchmark::State& state) {
  const engine::CartPendulumParams& p = *GroundTruth().cart_pendulum();
  for (auto _ : state) {
    state.PauseTiming();
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher(&config);
    btDbvtBroadphase broadphase;
    btMultiBodyConstraintSolver solver;
    btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
    world.setGravity(btVector3(0, -p.gravity_mps2, 0));
    btMultiBody body(2, 0.0, btVector3(0, 0, 0), true, false);
    const double M = p.cart_mass_kg(), m = p.pendulum_mass_kg(), l = p.com_length_m();
    body.setupPrismatic(0, M, btVector3(M * 0.01, M * 0.01, M * 0.01), -1, btQuaternion::getIdentity(),
                        btVector3(1, 0, 0), btVector3(0, 0, 0), btVector3(0, 0, 0), true);
    const double Ic = p.inertia_pivot_kgm2() - m * l * l, r = p.rig_bodies.rod.diameter_m / 2;
    body.setupRevolute(1, m, btVector3(Ic, m * r * r / 2, Ic), 0, btQuaternion::getIdentity(), btVector3(0, 0, 1),
                       btVector3(0, 0, 0), btVector3(0, l, 0), true);
    body.finalizeMultiDof();
    body.setLinearDamping(0);
    body.setAngularDamping(0);
    body.setCanSleep(false);
    body.setHasSelfCollision(false);
    body.setMaxCoordinateVelocity(1000.0);
    body.setJointPos(1, 0.05);
    world.addMultiBody(&body);
    btSphereShape marker(0.01);
    btMultiBodyLinkCollider c0(&body, 0), c1(&body, 1);
    for (btMultiBodyLinkCollider* c : {&c0, &c1}) {
      c->setCollisionShape(&marker);
      world.addCollisionObject(c, 0, 0);
    }
    body.getLink(0).m_collider = &c0;
    body.getLink(1).m_collider = &c1;
    btMultiBodyJointMotor servo(&body, 0, 0, 0, 1e4);
    world.addMultiBodyConstraint(&servo);
    state.ResumeTiming();
    for (int i = 0; i < 1000; ++i) {
      servo.setVelocityTarget(body.getJointVel(0) + 0.001 * 0.1);
      world.stepSimulation(0.001, 0);
    }
    benchmark::DoNotOptimize(body.getJointPos(1));
    state.PauseTiming();
    world.removeMultiBodyConstraint(&servo);
    world.removeCollisionObject(&c0);
    world.removeCollisionObject(&c1);
    world.removeMultiBody(&body);
    state.ResumeTiming();
  }
}
BENCHMARK(BM_BulletAlone)->Unit(benchmark::kMillisecond);

void BM_Plant(benchmark::State& state) {
  engine::BulletPlantOptions o;
  o.params = *GroundTruth().cart_pendulum();
  o.actuator = GroundTruth().actuator;
  o.force = GroundTruth().disturbance.force;
  Eigen::VectorXd x0(4);
  x0 << 0, 0.05, 0, 0;
  for (auto _ : state) {
    engine::BulletCartPendulum plant(o, x0);
    plant.SetInput(Eigen::VectorXd::Constant(1, 0.1));
    for (int i = 1; i <= 1000; ++i) plant.AdvanceTo(core::SecondsToTicks(i * 1e-3));
    benchmark::DoNotOptimize(plant.State());
  }
}
BENCHMARK(BM_Plant)->Unit(benchmark::kMillisecond);

void BM_GroundTruthLoop(benchmark::State& state) {
  const engine::Scene scene = GroundTruthFor(static_cast<double>(state.range(0)));
  engine::RunOptions o;
  o.keep_samples = false;
  std::int64_t rows = 0;
  o.sample_sink = [&rows](const engine::SampleRecord&) { ++rows; };
  for (auto _ : state) benchmark::DoNotOptimize(engine::RunClosedLoop(scene, o).metrics.SCP_m);
  benchmark::DoNotOptimize(rows);
}
BENCHMARK(BM_GroundTruthLoop)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

}  // namespace
