// Physics checks of the Bullet cart-pendulum against the model it stands for.
#include "engine/plant/bullet_plant.h"

#include <gtest/gtest.h>

#include "plant_test_util.h"

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace twin::engine {
namespace {

using core::SecondsToTicks;
using twin::testing::State;
using twin::testing::SwingOptions;

// complete elliptic integral of the first kind by the arithmetic-geometric mean
double EllipticK(double k) {
  double a = 1, b = std::sqrt(1 - k * k);
  for (int i = 0; i < 30; ++i) {
    const double an = (a + b) / 2;
    b = std::sqrt(a * b);
    a = an;
  }
  return M_PI / (2 * a);
}

TEST(BulletPlant, CartFollowsTheCommandedAcceleration) {
  BulletCartPendulum p(SwingOptions(), State(0, 0.01, 0, 0));
  p.SetInput(Eigen::VectorXd::Constant(1, 0.8));
  p.AdvanceTo(SecondsToTicks(0.25));
  EXPECT_NEAR(p.State()(2), 0.8 * 0.25, 1e-9);
  EXPECT_NEAR(p.State()(0), 0.5 * 0.8 * 0.25 * 0.25, 0.8 * 0.25 * 1e-3);  // within one step's worth
}

TEST(BulletPlant, SmallMotionsFollowTheLinearizedModel90) {
  const BulletPlantOptions o = SwingOptions();
  BulletCartPendulum p(o, State(0, 0, 0, 0));
  const control::PlantModel lin = o.params.Linearized();
  // 0.5 s pulse of 0.02 m/s², then 0.3 s coasting; exact solution of (90) alongside
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  auto propagate = [&](double u, double h) {
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(5, 5);
    M.topLeftCorner(4, 4) = lin.A;
    M.topRightCorner(4, 1) = lin.B;
    Eigen::VectorXd xi(5);
    xi << x, u;
    x = ((M * h).exp() * xi).head(4);
  };
  p.SetInput(Eigen::VectorXd::Constant(1, 0.02));
  double max_theta = 0;
  for (int i = 1; i <= 80; ++i) {
    const double t = i * 0.01;
    if (std::abs(t - 0.51) < 1e-9) p.SetInput(Eigen::VectorXd::Zero(1));
    p.AdvanceTo(SecondsToTicks(t));
    propagate(t <= 0.5 + 1e-9 ? 0.02 : 0.0, 0.01);
    const Eigen::VectorXd xb = p.State();
    max_theta = std::max(max_theta, std::abs(x(1)));
    EXPECT_NEAR(xb(1), x(1), 0.02 * std::abs(x(1)) + 2e-5) << "t = " << t;
    EXPECT_NEAR(xb(0), x(0), 0.02 * std::abs(x(0)) + 2e-5) << "t = " << t;
  }
  EXPECT_GT(max_theta, 0.01);  // the pulse really moved the pendulum
  EXPECT_LT(max_theta, 0.1);   // and the motion stayed small
}

TEST(BulletPlant, LargeSwingPeriodMatchesTheExactPendulum) {
  const BulletPlantOptions o = SwingOptions();
  const double amplitude = 2.0;  // rad from hanging
  BulletCartPendulum p(o, State(0, M_PI - amplitude, 0, 0));
  const CartPendulumParams& c = o.params;
  const double T_exact =
      4 * std::sqrt(c.inertia_pivot_kgm2() / (c.pendulum_mass_kg() * c.gravity_mps2 * c.com_length_m())) *
      EllipticK(std::sin(amplitude / 2));
  // time three crossings of the hanging position going the same way, by interpolation
  std::vector<double> crossings;
  double prev = p.State()(1) - M_PI;
  const double dt = 1e-4;
  for (int i = 1; crossings.size() < 4 && i < 200000; ++i) {
    p.AdvanceTo(SecondsToTicks(i * dt));
    const double now = p.State()(1) - M_PI;
    if (prev < 0 && now >= 0) crossings.push_back((i - 1) * dt + dt * (-prev) / (now - prev));
    prev = now;
  }
  ASSERT_EQ(crossings.size(), 4u);
  const double T = (crossings[3] - crossings[0]) / 3;
  EXPECT_NEAR(T / T_exact, 1.0, 0.005) << "T = " << T << " s, exact " << T_exact << " s";
  std::cout << "large swing: T = " << T << " s, exact " << T_exact << " s, ratio " << T / T_exact << "\n";
}

TEST(BulletPlant, EnergyDriftsLessThanOnePercentOver20s) {
  BulletCartPendulum p(SwingOptions(), State(0, M_PI - 1.0, 0.3, 0));
  const double E0 = p.PendulumEnergy();
  const double E_bottom = -0.109 * 9.81 * 0.25;  // reference: hanging at rest
  double worst = 0;
  for (int i = 1; i <= 200; ++i) {
    p.AdvanceTo(SecondsToTicks(i * 0.1));
    worst = std::max(worst, std::abs(p.PendulumEnergy() - E0));
  }
  // relative to the swing's energy above the bottom
  EXPECT_EQ(p.status(), RunStatus::kOk);
  EXPECT_NEAR(p.State()(2), 0.3, 1e-9);  // no input: the servo holds the cart's speed
  EXPECT_LT(worst / (E0 - E_bottom), 0.01);
  std::cout << "energy drift over 20 s: " << 100 * worst / (E0 - E_bottom) << "%\n";
}

TEST(BulletPlant, FailuresAreStatusesNotCrashes) {
  BulletPlantOptions o;
  o.params.rail_half_length_m = 0.05;
  BulletCartPendulum rail(o, State(0, 0, 0, 0));
  rail.SetInput(Eigen::VectorXd::Constant(1, 5.0));
  rail.AdvanceTo(SecondsToTicks(1.0));
  EXPECT_EQ(rail.status(), RunStatus::kRailLimit);
  EXPECT_NEAR(core::TicksToSeconds(rail.status_time()), std::sqrt(2 * 0.05 / 5.0), 2e-3);

  BulletCartPendulum fall(BulletPlantOptions{}, State(0, 0.1, 0, 0));
  fall.AdvanceTo(SecondsToTicks(3.0));
  EXPECT_EQ(fall.status(), RunStatus::kFell);
}

TEST(Actuator, LagAndLimits) {
  ActuatorConfig c;
  c.lag_s = 0.1;
  c.max_accel_mps2 = 2.0;
  c.max_speed_mps = 1.0;
  Actuator a(c);
  a.Command(5.0);  // clamped to 2
  double v = 0, accel = 0;
  for (int i = 0; i < 100; ++i) {
    accel = a.Step(0.001, v);
    v += accel * 0.001;
  }
  EXPECT_NEAR(accel, 2.0 * (1 - std::exp(-1.0)), 1e-3);  // one time constant
  for (int i = 0; i < 5000; ++i) v += a.Step(0.001, v) * 0.001;
  EXPECT_NEAR(v, 1.0, 1e-9);  // held at the speed limit
}

}  // namespace
}  // namespace twin::engine
