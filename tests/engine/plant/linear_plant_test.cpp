// The exact LTI plant (linear_plant.h) against closed-form solutions.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/plant/linear_plant.h"

namespace twin::engine {
namespace {

// x' = a x + b u + d A sin(ω t + φ) with u held, by variation of constants
// (∫ e^{-aτ} sin(ωτ + φ) dτ = −e^{-aτ} (a sin(ωτ + φ) + ω cos(ωτ + φ)) / (a² + ω²)):
//   x(t) = e^{at} x0 + (e^{at} − 1) b u / a
//          + d A [e^{at} (a sin φ + ω cos φ) − (a sin(ωt + φ) + ω cos(ωt + φ))] / (a² + ω²)
double ScalarSolution(double a, double b, double d, double amp, double w, double phi, double x0, double u, double t) {
  const double e = std::exp(a * t);
  const double forced = (e - 1.0) / a * b * u;
  const double sine = d * amp * (e * (a * std::sin(phi) + w * std::cos(phi)) -
                                 (a * std::sin(w * t + phi) + w * std::cos(w * t + phi))) /
                      (a * a + w * w);
  return e * x0 + forced + sine;
}

TEST(LinearPlant, ScalarSystemWithHeldInputAndSineFollowsTheClosedForm) {
  const double a = -0.7, b = 2.0, d = 0.5, amp = 0.3, w = 2.0, phi = 0.4, x0 = 1.2;
  control::PlantModel model;
  model.A = Eigen::MatrixXd::Constant(1, 1, a);
  model.B = Eigen::MatrixXd::Constant(1, 1, b);
  model.D = Eigen::MatrixXd::Constant(1, 1, d);
  SineDisturbanceConfig sine;
  sine.amplitude = {amp};
  sine.frequency_rad_s = w;
  sine.phase_rad = phi;
  LinearPlant plant(model, &sine, Eigen::VectorXd::Constant(1, x0));
  const double u = 0.25;
  plant.SetInput(Eigen::VectorXd::Constant(1, u));
  // uneven intervals, to 3.7 s
  const std::vector<Tick> steps_ns = {100'000'000, 37'000'000, 100'000'000, 463'000'000, 37'000'000, 3'000'000'000};
  Tick t_ns = 0;
  for (const Tick dt : steps_ns) {
    t_ns += dt;
    plant.AdvanceTo(t_ns);
    const double t = core::TicksToSeconds(t_ns);
    EXPECT_NEAR(plant.State()(0), ScalarSolution(a, b, d, amp, w, phi, x0, u, t), 1e-12) << "t = " << t;
  }
  EXPECT_EQ(plant.status(), RunStatus::kOk);
}

// the double integrator x1' = x2, x2' = u: x1 = x1₀ + x2₀ t + u t²/2 exactly
TEST(LinearPlant, DoubleIntegratorIsAParabola) {
  control::PlantModel model;
  model.A = Eigen::MatrixXd::Zero(2, 2);
  model.A(0, 1) = 1.0;
  model.B = Eigen::MatrixXd::Zero(2, 1);
  model.B(1, 0) = 1.0;
  Eigen::VectorXd x0(2);
  x0 << 0.1, -0.3;
  LinearPlant plant(model, nullptr, x0);
  plant.SetInput(Eigen::VectorXd::Constant(1, 0.8));
  plant.AdvanceTo(2'500'000'000);
  const double t = 2.5;
  EXPECT_NEAR(plant.State()(0), 0.1 - 0.3 * t + 0.4 * t * t, 1e-12);
  EXPECT_NEAR(plant.State()(1), -0.3 + 0.8 * t, 1e-12);
}

}  // namespace
}  // namespace twin::engine
