#include "control/riccati.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "control/linalg.h"
#include "control/lyapunov.h"
#include "paper_test_data.h"

namespace twin::control {
namespace {

Matrix RandomMatrix(int r, int c, std::mt19937& gen) {
  std::normal_distribution<double> normal(0, 1);
  Matrix M(r, c);
  for (int i = 0; i < M.size(); ++i) M.data()[i] = normal(gen);
  return M;
}

TEST(Riccati, CareResidualAndStabilityOnRandomSystems) {
  std::mt19937 gen(11);
  for (int n : {2, 4, 7, 10}) {
    const Matrix A = RandomMatrix(n, n, gen);
    const Matrix B = RandomMatrix(n, 2, gen);
    const Matrix C = RandomMatrix(n, n, gen);
    const Matrix Q = C.transpose() * C;
    const Matrix R = Matrix::Identity(2, 2) * 0.5;
    const LqrResult lqr = ContinuousLqr(A, B, Q, R);
    EXPECT_LT(CareResidual(A, B, Q, R, lqr.X), 1e-10) << "n = " << n;
    const auto eig = Eigenvalues(A + B * lqr.K);
    EXPECT_LT(eig.real().maxCoeff(), 0.0);
  }
}

TEST(Riccati, DareResidualOnRandomAndSingularSystems) {
  std::mt19937 gen(12);
  for (int n : {2, 5, 9, 12}) {
    Matrix A = RandomMatrix(n, n, gen) / std::sqrt(n);
    A.col(0).setZero();  // singular A, as 𝒜 of (10) is
    const Matrix B = RandomMatrix(n, 1, gen);
    const Matrix Q = Matrix::Identity(n, n);
    const Matrix R = Matrix::Identity(1, 1);
    const LqrResult lqr = DiscreteLqr(A, B, Q, R);
    EXPECT_LT(DareResidual(A, B, Q, R, lqr.X), 1e-10) << "n = " << n;
    EXPECT_LT(SpectralRadius(A + B * lqr.K), 1.0);
  }
}

TEST(Riccati, NotStabilizableIsAnError) {
  Matrix A = Matrix::Identity(2, 2);  // unstable mode 2 not reached by B
  Matrix B(2, 1);
  B << 1, 0;
  const Matrix Q = Matrix::Identity(2, 2), R = Matrix::Identity(1, 1);
  EXPECT_THROW(SolveCare(A, B, Q, R), DesignError);
  EXPECT_THROW(SolveDare(2 * A, B, Q, R), DesignError);
  EXPECT_THROW(SolveCare(A, B, Q, -R), DesignError);
}

TEST(Lyapunov, ResidualOnRandomSchurMatrices) {
  std::mt19937 gen(13);
  for (int n : {1, 3, 8, 12}) {
    Matrix F = RandomMatrix(n, n, gen);
    F *= 0.95 / SpectralRadius(F);
    const Matrix Q = Matrix::Identity(n, n);
    const Matrix P = SolveDiscreteLyapunov(F, Q);
    EXPECT_LT(DiscreteLyapunovResidual(F, Q, P), 1e-12) << "n = " << n;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix>(P).eigenvalues().minCoeff(), 0.0);
  }
  EXPECT_THROW(SolveDiscreteLyapunov(Matrix::Identity(2, 2), Matrix::Identity(2, 2)), DesignError);
}

}  // namespace
}  // namespace twin::control
