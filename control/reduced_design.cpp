#include "control/reduced_design.h"

namespace twin::control {
namespace {
Matrix InversePower(const Matrix& Abar_inv, int p) {
  Matrix out = Matrix::Identity(Abar_inv.rows(), Abar_inv.cols());
  for (int i = 0; i < p; ++i) out = Abar_inv * out;
  return out;
}
}  // namespace

Matrix ReducedInputMatrix(const Discretization& disc, int N2) {
  const Matrix Ainv = disc.Abar.inverse();  // e^{-AΔ}, always invertible
  return InversePower(Ainv, N2) * disc.B1 + InversePower(Ainv, N2 + 1) * disc.B2;
}

Matrix ReducedToExtendedGain(const Discretization& disc, const ExtendedSystem& ext, const MatrixRef& Kz) {
  const int n = ext.n, m = ext.m, N2 = ext.N2;
  const Matrix Ainv = disc.Abar.inverse();
  Matrix K = Matrix::Zero(Kz.rows(), ext.dim());
  K.leftCols(n) = Kz;
  // (14): u_{k-N2+j+1} is history index N2-j-1; u_{k-N2+j} is index N2-j
  for (int j = 0; j <= N2 - 1; ++j) K.middleCols(n + (N2 - j - 1) * m, m) += Kz * InversePower(Ainv, j + 1) * disc.B1;
  for (int j = 0; j <= N2; ++j) K.middleCols(n + (N2 - j) * m, m) += Kz * InversePower(Ainv, j + 1) * disc.B2;
  return K;
}

}  // namespace twin::control
