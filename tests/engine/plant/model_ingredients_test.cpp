// The model ingredients of what-if studies, each against its equation: Coulomb
// friction at the pivot stops a slow swing when the friction oscillator predicts, a
// force-limited drive loses to rail friction at the predicted deceleration, the
// velocity estimates follow their difference equations, and a design-model error
// changes the design but not the plant.
#include <gtest/gtest.h>

#include "plant_test_util.h"

#include <cmath>

#include "engine/core/random.h"
#include "engine/loop/sensing.h"
#include "engine/plant/bullet_plant.h"
#include "engine/scene/scene.h"
#include "scene_test_util.h"

namespace twin::engine {
namespace {

using core::SecondsToTicks;
using twin::testing::State;
using twin::testing::SwingOptions;

// The hanging pendulum (θ = π + φ, cart held) with Coulomb torque T_c: J φ'' = -k φ ∓ T_c,
// k = m g l. Each half swing, of length π √(J/k) exactly, turns about ±c = ±T_c/k, so
// the turning points are φ_{n+1} = -(φ_n ∓ 2c); it sticks at the first with |φ| ≤ c.
TEST(ModelIngredients, PivotCoulombFrictionStopsASlowSwingWhenPredicted) {
  BulletPlantOptions o = SwingOptions();
  const CartPendulumParams& p = o.params;
  const double k = p.pendulum_mass_kg() * p.gravity_mps2 * p.com_length_m();
  const double J = p.inertia_pivot_kgm2();
  const double c = 0.005;
  o.params.pivot_coulomb_Nm = c * k;
  const double phi0 = 0.047;
  // the prediction: 0.047 → -0.037 → 0.027 → -0.017 → 0.007 → 0.003 (sticks, |φ| < c)
  std::vector<double> turns = {phi0};
  while (std::abs(turns.back()) > c) {
    const double phi = turns.back();
    turns.push_back(-(phi - (phi > 0 ? 2 * c : -2 * c)));
  }
  ASSERT_EQ(turns.size(), 6u);
  const double half_period_s = M_PI * std::sqrt(J / k);
  const double stop_s = (turns.size() - 1) * half_period_s;

  BulletCartPendulum plant(o, State(0, M_PI + phi0, 0, 0));
  plant.SetInput(Eigen::VectorXd::Zero(1));
  double last_moving_s = 0, prev_w = 0;
  std::vector<double> seen_turns = {phi0};
  for (int i = 1; i <= static_cast<int>((stop_s + 1.0) * 1000); ++i) {
    plant.AdvanceTo(SecondsToTicks(i * 1e-3));
    const double w = plant.State()(3);
    if (std::abs(w) > 1e-4) last_moving_s = i * 1e-3;
    if (prev_w * w < 0 || (prev_w != 0 && w == 0)) seen_turns.push_back(plant.State()(1) - M_PI);
    prev_w = w;
  }
  EXPECT_NEAR(last_moving_s, stop_s, 0.02 * stop_s) << "predicted " << stop_s << " s";
  EXPECT_NEAR(plant.State()(1) - M_PI, turns.back(), 5e-4);
  ASSERT_GE(seen_turns.size(), 5u);
  for (size_t n = 0; n < 5; ++n) EXPECT_NEAR(seen_turns[n], turns[n], 5e-4) << "turning point " << n;
  EXPECT_NEAR(plant.State()(0), 0.0, 1e-9);  // the stiff servo held the cart
}

// A cart coasting at v0 (commanded acceleration 0) against rail Coulomb friction F_c:
// a stiff servo keeps v0; a drive limited to F_max < F_c decelerates at
// (F_c - F_max) / M_eff and stops after v0 M_eff / (F_c - F_max), M_eff between the
// cart's mass and the cart's plus the pendulum's (the hanging rod lags the cart).
TEST(ModelIngredients, ALimitedDriveLosesToRailFriction) {
  BulletPlantOptions o = SwingOptions();
  o.params.rail_coulomb_N = 3.0;
  const double v0 = 0.2;
  {
    BulletCartPendulum stiff(o, State(0, M_PI, v0, 0));
    stiff.SetInput(Eigen::VectorXd::Zero(1));
    stiff.AdvanceTo(SecondsToTicks(0.5));
    EXPECT_NEAR(stiff.State()(2), v0, 1e-6);
  }
  o.actuator.max_force_N = 1.0;
  BulletCartPendulum limited(o, State(0, M_PI, v0, 0));
  limited.SetInput(Eigen::VectorXd::Zero(1));
  double stop_s = -1;
  for (int i = 1; i <= 2000 && stop_s < 0; ++i) {
    limited.AdvanceTo(SecondsToTicks(i * 1e-3));
    if (limited.State()(2) < 1e-6) stop_s = i * 1e-3;
  }
  const double M = o.params.cart_mass_kg(), m = o.params.pendulum_mass_kg(), dF = 3.0 - 1.0;
  EXPECT_GE(stop_s, v0 * M / dF - 2e-3);
  EXPECT_LE(stop_s, v0 * (M + m) / dF + 2e-3);
  limited.AdvanceTo(SecondsToTicks(stop_s + 0.5));
  EXPECT_NEAR(limited.State()(2), 0.0, 1e-6);  // then it sticks
}

// viscous rail friction against a free cart (no drive force): v = v0 e^{-b t / M_eff}
TEST(ModelIngredients, ViscousRailFrictionDecaysAFreeCart) {
  BulletPlantOptions o = SwingOptions();
  o.params.rail_viscous_Ns_per_m = 2.0;
  o.actuator.max_force_N = 0.0;
  BulletCartPendulum cart(o, State(0, M_PI, 0.2, 0));
  cart.SetInput(Eigen::VectorXd::Zero(1));
  cart.AdvanceTo(SecondsToTicks(0.4));
  const double M = o.params.cart_mass_kg(), m = o.params.pendulum_mass_kg();
  const double v = cart.State()(2);
  EXPECT_LE(v, 0.2 * std::exp(-2.0 * 0.4 / (M + m)) + 1e-4);
  EXPECT_GE(v, 0.2 * std::exp(-2.0 * 0.4 / M) - 1e-4);
}

// The band-limited force: standard deviation amplitude_N and autocorrelation
// e^{-2π B τ}, measured over 2·10⁵ steps of 1 ms (B = 5 Hz: correlation time 32 ms)
TEST(ModelIngredients, BandLimitedForceHasItsVarianceAndCorrelation) {
  BandLimitedForce c;
  c.amplitude_N = 0.3;
  c.bandwidth_hz = 5.0;
  GaussMarkovForce f(c);
  core::Rng rng(3, "test/force");
  const int n = 200000, lag = 20;  // 20 ms
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = f.At_N(SecondsToTicks(i * 1e-3), rng);
  double mean = 0, var = 0, cov = 0;
  for (double v : x) mean += v / n;
  for (int i = 0; i < n; ++i) var += (x[i] - mean) * (x[i] - mean) / n;
  for (int i = 0; i + lag < n; ++i) cov += (x[i] - mean) * (x[i + lag] - mean) / (n - lag);
  // the estimates' standard errors with 2e5 samples of a 32 ms process: ~2 % for σ
  EXPECT_NEAR(std::sqrt(var), 0.3, 0.3 * 0.04);
  EXPECT_NEAR(cov / var, std::exp(-2 * M_PI * 5.0 * 0.020), 0.03);
  EXPECT_NEAR(mean, 0.0, 0.3 * 0.05);
  // the same time twice gives the same force (the plant splits steps at events)
  EXPECT_EQ(f.At_N(SecondsToTicks((n - 1) * 1e-3), rng), x.back());
}

TEST(ModelIngredients, VelocityEstimatesFollowTheirDifferenceEquations) {
  const double h = 0.02, fc = 5.0, a = std::exp(-2 * M_PI * fc * h);
  VelocityEstimator difference(VelocityEstimate::kDifference, fc), filtered(VelocityEstimate::kFiltered, fc),
      source(VelocityEstimate::kSource, fc);
  for (int n = 0; n < 20; ++n) {
    const double t = n * h;
    Eigen::VectorXd x = State(0.1 * t, -0.2 * t, 7, 8), y = x, z = x;
    difference.Apply(t, x);
    filtered.Apply(t, y);
    source.Apply(t, z);
    EXPECT_EQ(z(2), 7);  // untouched
    if (n == 0) {
      EXPECT_EQ(x(2), 0.0);  // no earlier position: zero
      continue;
    }
    EXPECT_NEAR(x(2), 0.1, 1e-12);
    EXPECT_NEAR(x(3), -0.2, 1e-12);
    // a ramp through the low-pass from rest: c (1 - a^n)
    EXPECT_NEAR(y(2), 0.1 * (1 - std::pow(a, n)), 1e-12);
    EXPECT_NEAR(y(3), -0.2 * (1 - std::pow(a, n)), 1e-12);
  }
}

TEST(ModelIngredients, ADesignModelErrorChangesTheDesignNotThePlant) {
  const std::string file = twin::testing::SourcePath("scenes/bench_nipvss_fast.yaml");
  const Scene nominal = LoadScene(file);
  const Scene wrong = LoadScene(file, {"plant.design_lmg_over_J_factor=1.2", "plant.design_ml_over_J_factor=0.9"});
  // (90): A(3,1) = lmg/J, B(3) = ml/J
  EXPECT_NEAR(wrong.design.plant.A(3, 1), 1.2 * nominal.design.plant.A(3, 1), 1e-12);
  EXPECT_NEAR(wrong.design.plant.B(3, 0), 0.9 * nominal.design.plant.B(3, 0), 1e-12);
  // the baseline's own model (29.4, 3.0) carries the same error
  EXPECT_NEAR(wrong.design.baseline.model.A(3, 1), 1.2 * 29.4, 1e-12);
  EXPECT_NEAR(wrong.design.baseline.model.B(3, 0), 0.9 * 3.0, 1e-12);
  EXPECT_NEAR(nominal.design.baseline.model.A(3, 1), 29.4, 1e-12);
  const control::PlantModel plant = wrong.cart_pendulum()->Linearized();
  EXPECT_NEAR(plant.A(3, 1), nominal.design.plant.A(3, 1), 1e-12);
  const control::Design a = control::DesignController(nominal.design), b = control::DesignController(wrong.design);
  EXPECT_GT((a.K - b.K).norm(), 0.01 * a.K.norm());
}

}  // namespace
}  // namespace twin::engine
