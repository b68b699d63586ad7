#include "control/lyapunov.h"

#include <sstream>

#include "control/linalg.h"

namespace twin::control {

double SpectralRadius(const MatrixRef& F) {
  if (F.rows() == 0) return 0.0;
  return Eigenvalues(F).cwiseAbs().maxCoeff();
}

Matrix SolveDiscreteLyapunov(const MatrixRef& F, const MatrixRef& Q) {
  const double rho = SpectralRadius(F);
  if (!(rho < 1.0)) {
    std::ostringstream why;
    why << "the closed loop 𝒜 + 𝓑K is not Schur (spectral radius " << rho << "), so (12) has no solution";
    throw DesignError(why.str());
  }
  Matrix P = Q;
  Matrix Fj = F;
  for (int it = 0; it < 64; ++it) {
    const Matrix step = Fj.transpose() * P * Fj;
    P += step;
    Fj = Fj * Fj;
    if (step.norm() <= 1e-17 * P.norm() || Fj.norm() <= 1e-300) break;
  }
  return (P + P.transpose()) / 2;
}

double DiscreteLyapunovResidual(const MatrixRef& F, const MatrixRef& Q, const MatrixRef& P) {
  return (F.transpose() * P * F - P + Q).norm() / (Q.norm() + P.norm());
}

}  // namespace twin::control
