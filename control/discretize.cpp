#include "control/discretize.h"

#include <cmath>
#include <sstream>

#include "control/linalg.h"

namespace twin::control {

Matrix InputIntegral(const MatrixRef& A, const MatrixRef& B, double t_s) {
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  Matrix M = Matrix::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * t_s;
  M.topRightCorner(n, m) = B * t_s;
  const Matrix E = Expm(M);
  return E.topRightCorner(n, m);
}

std::string CheckNominalDelay(double period_s, double tau_ca_nominal_s, int N2) {
  std::ostringstream why;
  if (!(period_s > 0.0) || !std::isfinite(period_s)) {
    why << "the sampling period must be > 0 s (got " << period_s << ")";
  } else if (N2 < 1) {
    why << "N2 must be ≥ 1 (got " << N2 << ")";
  } else if (N2 == 1 && tau_ca_nominal_s == 0.0) {
    // Section VII-B: τ̄ca = 0 with N2 = 1
  } else if (!(tau_ca_nominal_s > (N2 - 1) * period_s && tau_ca_nominal_s <= N2 * period_s)) {
    why << "tau_ca_nominal_s = " << tau_ca_nominal_s << " s must lie in ((N2-1)Δ, N2Δ] = (" << (N2 - 1) * period_s
        << ", " << N2 * period_s << "] for N2 = " << N2 << " (equation (5)); τ̄ca = 0 is allowed with N2 = 1";
  }
  return why.str();
}

Discretization Discretize(const MatrixRef& A, const MatrixRef& B, double period_s, double tau_ca_nominal_s, int N2) {
  if (A.rows() != A.cols() || B.rows() != A.rows()) {
    throw DesignError("plant matrices do not fit: A must be n×n and B n×m");
  }
  if (const std::string why = CheckNominalDelay(period_s, tau_ca_nominal_s, N2); !why.empty()) {
    throw DesignError(why);
  }
  const double late_s = N2 * period_s - tau_ca_nominal_s;  // length of the B1 part
  Discretization d;
  d.Abar = Expm(A * period_s);
  d.B1 = InputIntegral(A, B, late_s);
  d.B2 = InputIntegral(A, B, period_s) - d.B1;
  return d;
}

DeltaB DelayPerturbation(const MatrixRef& A, const MatrixRef& B, double period_s, double tau_ca_nominal_s, int N2,
                         double delta_tau_s) {
  if (const std::string why = CheckNominalDelay(period_s, tau_ca_nominal_s, N2); !why.empty()) {
    throw DesignError(why);
  }
  if (!(delta_tau_s >= 0.0 && delta_tau_s <= period_s)) {
    throw DesignError("the delay uncertainty must lie in [0, Δ] (equation (6))");
  }
  const double slack_s = N2 * period_s - tau_ca_nominal_s;  // N2Δ - τ̄ca
  DeltaB out;
  if (delta_tau_s > slack_s) {
    // case 2 (25): the command arrives after s_{k+1}
    out.DeltaB1 = InputIntegral(A, B, slack_s);
    const double over_s = tau_ca_nominal_s + delta_tau_s - N2 * period_s;
    out.DeltaB2 = InputIntegral(A, B, period_s) - InputIntegral(A, B, period_s - over_s);
  } else {
    // case 1 (21): ∫_{slack-Δτ}^{slack} e^{Aσ} dσ B
    out.DeltaB1 = InputIntegral(A, B, slack_s) - InputIntegral(A, B, slack_s - delta_tau_s);
    out.DeltaB2 = Matrix::Zero(B.rows(), B.cols());
  }
  return out;
}

}  // namespace twin::control
