#include "control/discretize.h"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "paper_test_data.h"

namespace twin::control {
namespace {

// Γ(t) = ∫_0^t e^{Aθ} dθ B by composite Simpson's rule
Matrix SimpsonIntegral(const Matrix& A, const Matrix& B, double t) {
  const int steps = 2000;
  const double h = t / steps;
  Matrix sum = Matrix::Zero(B.rows(), B.cols());
  for (int i = 0; i <= steps; ++i) {
    const double w = (i == 0 || i == steps) ? 1 : (i % 2 ? 4 : 2);
    sum += w * (A * (i * h)).exp() * B;
  }
  return sum * h / 3;
}

TEST(Discretize, IntegralsMatchQuadrature) {
  const DesignSpec s = testing::Section6Spec();
  const Discretization d = Discretize(s.plant.A, s.plant.B, 0.8, 1.56, 2);
  // B1 covers the last N2Δ - τ̄ca = 0.04 s, B2 the rest of the period
  EXPECT_LT((d.B1 - SimpsonIntegral(s.plant.A, s.plant.B, 0.04)).norm(), 1e-12);
  EXPECT_LT((d.B1 + d.B2 - SimpsonIntegral(s.plant.A, s.plant.B, 0.8)).norm(), 1e-12);
  EXPECT_LT((d.Abar - (s.plant.A * 0.8).exp()).norm(), 1e-14);
}

TEST(Discretize, ZeroNominalDelayIsPlainZeroOrderHold) {
  const PlantModel p = testing::NipvssModel();
  const Discretization d = Discretize(p.A, p.B, 0.02, 0.0, 1);
  EXPECT_EQ(d.B2.norm(), 0.0);
  // cart: α gains Δ²/2 per unit acceleration
  EXPECT_NEAR(d.B1(0, 0), 0.02 * 0.02 / 2, 1e-15);
  EXPECT_NEAR(d.B1(2, 0), 0.02, 1e-15);
}

TEST(Discretize, RejectsDelayOutsideEquation5) {
  const PlantModel p = testing::NipvssModel();
  EXPECT_THROW(Discretize(p.A, p.B, 0.02, 0.03, 1), DesignError);
  EXPECT_THROW(Discretize(p.A, p.B, 0.02, 0.02, 2), DesignError);
  EXPECT_THROW(Discretize(p.A, p.B, 0.0, 0.0, 1), DesignError);
  EXPECT_THROW(Discretize(p.A, p.B, -0.1, 0.0, 1), DesignError);
  EXPECT_NO_THROW(Discretize(p.A, p.B, 0.02, 0.02, 1));
  EXPECT_NO_THROW(Discretize(p.A, p.B, 0.02, 0.021, 2));
}

TEST(Discretize, DelayPerturbationCases29And30) {
  const DesignSpec s = testing::Section6Spec();
  const Matrix& A = s.plant.A;
  const Matrix& B = s.plant.B;
  // case 1: Δτ = 0.03 ≤ N2Δ - τ̄ca = 0.04: ΔB1 covers [0.01, 0.04] of the B1 window
  DeltaB c1 = DelayPerturbation(A, B, 0.8, 1.56, 2, 0.03);
  EXPECT_LT((c1.DeltaB1 - (SimpsonIntegral(A, B, 0.04) - SimpsonIntegral(A, B, 0.01))).norm(), 1e-12);
  EXPECT_EQ(c1.DeltaB2.norm(), 0.0);
  // case 2: Δτ = 0.08 > 0.04: ΔB1 = B1, ΔB2 covers the last 0.04 s of the next period
  DeltaB c2 = DelayPerturbation(A, B, 0.8, 1.56, 2, 0.08);
  const Discretization d = Discretize(A, B, 0.8, 1.56, 2);
  EXPECT_LT((c2.DeltaB1 - d.B1).norm(), 1e-14);
  EXPECT_LT((c2.DeltaB2 - (SimpsonIntegral(A, B, 0.8) - SimpsonIntegral(A, B, 0.76))).norm(), 1e-12);
  // zero uncertainty: no perturbation (Remark 5)
  DeltaB c0 = DelayPerturbation(A, B, 0.8, 1.56, 2, 0.0);
  EXPECT_LT(c0.DeltaB1.norm() + c0.DeltaB2.norm(), 1e-15);
}

}  // namespace
}  // namespace twin::control
