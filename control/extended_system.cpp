#include "control/extended_system.h"

#include <string>

namespace twin::control {

int HistoryLength(int N1, int N2, bool short_tail) { return N1 + N2 + (short_tail ? 1 : 2); }

ExtendedSystem BuildExtendedSystem(const Discretization& disc, int N1, int N2, bool short_tail) {
  if (N1 < 1 || N2 < 1) {
    throw DesignError("N1 and N2 must be ≥ 1 (got N1 = " + std::to_string(N1) + ", N2 = " + std::to_string(N2) + ")");
  }
  ExtendedSystem ext;
  ext.n = static_cast<int>(disc.Abar.rows());
  ext.m = static_cast<int>(disc.B1.cols());
  ext.history = HistoryLength(N1, N2, short_tail);
  ext.N2 = N2;
  const int n = ext.n, m = ext.m, H = ext.history;
  ext.A = Matrix::Zero(ext.dim(), ext.dim());
  ext.B = Matrix::Zero(ext.dim(), m);
  // first block row: x(s_{k+1}) = Abar x + B1 u_{k-N2+1} + B2 u_{k-N2}   (9)
  ext.A.topLeftCorner(n, n) = disc.Abar;
  ext.A.block(0, n + (N2 - 1) * m, n, m) = disc.B1;
  ext.A.block(0, n + N2 * m, n, m) = disc.B2;
  // the new input enters block 0; older inputs shift down by one block
  ext.B.block(n, 0, m, m).setIdentity();
  for (int j = 1; j < H; ++j) {
    ext.A.block(n + j * m, n + (j - 1) * m, m, m).setIdentity();
  }
  return ext;
}

PredictionMap Prediction(const Discretization& disc, const ExtendedSystem& ext, int d) {
  const int n = ext.n, m = ext.m, H = ext.history, N2 = ext.N2;
  if (d < 0 || N2 + d > H - 1) {
    throw DesignError("prediction horizon d = " + std::to_string(d) +
                      " needs inputs the extended state does not hold (d ≤ " + std::to_string(H - 1 - N2) + ")");
  }
  PredictionMap map;
  map.Phi = Matrix::Identity(n, n);
  map.Psi = Matrix::Zero(n, H * m);
  if (d == 0) return map;
  // (13): Abar^d x(s_{k-d}) + Abar^{d-1} B2 u_{k-N2-d} + B1 u_{k-N2}
  //       + Σ_{i=1}^{d-1} (Abar^i B1 + Abar^{i-1} B2) u_{k-N2-i}
  std::vector<Matrix> Abar_pow(d + 1);
  Abar_pow[0] = Matrix::Identity(n, n);
  for (int i = 1; i <= d; ++i) Abar_pow[i] = disc.Abar * Abar_pow[i - 1];
  map.Phi = Abar_pow[d];
  auto block = [&](int i) { return map.Psi.block(0, (N2 + i) * m, n, m); };
  block(d) += Abar_pow[d - 1] * disc.B2;
  block(0) += disc.B1;
  for (int i = 1; i <= d - 1; ++i) block(i) += Abar_pow[i] * disc.B1 + Abar_pow[i - 1] * disc.B2;
  return map;
}

Vector PredictState(const Discretization& disc, const ExtendedSystem& ext, int d, const VectorRef& x_measured,
                    const VectorRef& history) {
  const int m = ext.m, N2 = ext.N2;
  if (d < 0 || (N2 + d + 1) * m > history.size()) {
    throw DesignError("prediction horizon d = " + std::to_string(d) + " needs " + std::to_string(N2 + d + 1) +
                      " past inputs, the history holds " + std::to_string(history.size() / std::max(m, 1)));
  }
  auto u = [&](int i) { return history.segment(i * m, m); };  // u_{k-i}
  Vector x = x_measured;
  // x̂(s_{k-j+1}) = Abar x̂(s_{k-j}) + B1 u_{k-N2-j+1} + B2 u_{k-N2-j}, j = d..1
  for (int j = d; j >= 1; --j) {
    x = disc.Abar * x + disc.B1 * u(N2 + j - 1) + disc.B2 * u(N2 + j);
  }
  return x;
}

Vector ExtendedState(const ExtendedSystem& ext, const VectorRef& x, const VectorRef& history) {
  Vector z;
  ExtendedStateInto(ext, x, history, z);
  return z;
}

void ExtendedStateInto(const ExtendedSystem& ext, const VectorRef& x, const VectorRef& history, Vector& z) {
  z.resize(ext.dim());
  z.head(ext.n) = x;
  z.tail(ext.history * ext.m) = history.head(ext.history * ext.m);
}

Matrix DStepGain(const Discretization& disc, const ExtendedSystem& ext, const MatrixRef& K, int d) {
  const int n = ext.n;
  const PredictionMap map = Prediction(disc, ext, d);
  const Matrix Kx = K.leftCols(n);
  Matrix Kd(K.rows(), K.cols());
  Kd.leftCols(n) = Kx * map.Phi;
  Kd.rightCols(K.cols() - n) = K.rightCols(K.cols() - n) + Kx * map.Psi;
  return Kd;
}

}  // namespace twin::control
