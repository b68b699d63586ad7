#include "control/stability_bounds.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "control/lyapunov.h"

namespace twin::control {
namespace {
double Norm2(const MatrixRef& M) {
  if (M.size() == 0) return 0.0;
  return Eigen::JacobiSVD<Matrix>(M).singularValues()(0);
}
}  // namespace

double Theta(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Abar, double period_s, int dmax) {
  const double a = Norm2(Abar);
  const double growth = std::exp(Norm2(A) * period_s) * Norm2(B);
  const double sum = std::abs(a - 1.0) < 1e-12 ? dmax : (std::pow(a, dmax) - 1.0) / (a - 1.0);
  return 2.0 * std::sqrt(2.0) * sum * growth;
}

Theorem1Bounds ComputeTheorem1(const MatrixRef& A, const MatrixRef& B, const Discretization& disc,
                               const ExtendedSystem& ext, const MatrixRef& K, double period_s, int N1, double epsilon,
                               double gamma) {
  if (!(epsilon > 0.0)) throw DesignError("analysis.epsilon must be > 0", DesignError::Part::kAnalysis);
  Theorem1Bounds out;
  const Matrix BK = ext.B * K;
  const Matrix F = ext.A + BK;
  out.P = SolveDiscreteLyapunov(F, epsilon * Matrix::Identity(F.rows(), F.cols()));
  Eigen::SelfAdjointEigenSolver<Matrix> eig(out.P);
  out.lambda_min_P = eig.eigenvalues().minCoeff();
  out.lambda_max_P = eig.eigenvalues().maxCoeff();
  if (!(gamma > 0.0 && gamma < std::min(out.lambda_max_P, epsilon))) {
    std::ostringstream why;
    why << "analysis.gamma = " << gamma << " must lie in (0, min{λmax(P), ε}) = (0, "
        << std::min(out.lambda_max_P, epsilon) << ")";
    throw DesignError(why.str(), DesignError::Part::kAnalysis);
  }
  const double g = std::exp(Norm2(A) * period_s) * Norm2(B);  // e^{‖A‖Δ}‖B‖
  const double nBK = Norm2(BK), nF = Norm2(F), nP = out.lambda_max_P;
  const double r2 = std::sqrt(2.0);
  auto alpha = [&](double th) { return (8.0 * g * g + nBK * nBK * th * th + 4.0 * r2 * nBK * g * th) * nP; };
  auto beta = [&](double th) { return (4.0 * r2 * nF * g + 2.0 * nF * nBK * th) * nP; };
  auto mu_star = [&](double a, double b) {
    return std::min((std::sqrt(b * b + 4.0 * a * (epsilon - gamma)) - b) / (2.0 * a), period_s);
  };
  out.Theta = Theta(A, B, disc.Abar, period_s, N1 - 1);
  out.alpha = alpha(out.Theta);
  out.beta = beta(out.Theta);
  out.mu_star_s = mu_star(out.alpha, out.beta);
  out.Theta_eq57 = Theta(A, B, disc.Abar, period_s, N1);
  out.mu_star_eq57_s = mu_star(alpha(out.Theta_eq57), beta(out.Theta_eq57));
  out.M = std::sqrt(out.lambda_max_P / out.lambda_min_P);
  out.eta = std::sqrt(1.0 - gamma / out.lambda_max_P);
  return out;
}

}  // namespace twin::control
