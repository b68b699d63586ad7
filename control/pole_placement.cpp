#include "control/pole_placement.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "control/linalg.h"

namespace twin::control {
namespace {

// pairs each complex pole with its conjugate; returns real poles and one of each pair
void SplitPoles(const Poles& poles, std::vector<double>* real, Poles* pairs) {
  std::vector<bool> used(poles.size(), false);
  for (size_t i = 0; i < poles.size(); ++i) {
    if (used[i]) continue;
    const auto p = poles[i];
    const double scale = std::max(1.0, std::abs(p));
    if (std::abs(p.imag()) <= 1e-12 * scale) {
      real->push_back(p.real());
      used[i] = true;
      continue;
    }
    bool found = false;
    for (size_t j = i + 1; j < poles.size(); ++j) {
      if (!used[j] && std::abs(poles[j] - std::conj(p)) <= 1e-9 * scale) {
        used[i] = used[j] = true;
        pairs->push_back(p);
        found = true;
        break;
      }
    }
    if (!found) throw DesignError("complex poles must come in conjugate pairs");
  }
}

Matrix PlaceSingleInput(const MatrixRef& A, const Eigen::Ref<const Vector>& b, const Poles& poles) {
  const Eigen::Index n = A.rows();
  // orthogonal T0 with T0' b = beta e1
  Eigen::HouseholderQR<Matrix> qr(b);
  const Matrix T0 = qr.householderQ();
  const double beta = (T0.transpose() * b)(0);
  // Hessenberg reduction keeps e1 fixed, so T' b = beta e1 still holds
  Eigen::HessenbergDecomposition<Matrix> hess(T0.transpose() * A * T0);
  const Matrix H = hess.matrixH();
  const Matrix T = T0 * Matrix(hess.matrixQ());

  const double scale = std::max({A.norm(), b.norm(), 1.0});
  double chain = beta;
  if (std::abs(beta) <= 1e-12 * scale) throw DesignError("the input matrix is zero: the pair is not controllable");
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double h = H(i + 1, i);
    if (std::abs(h) <= 1e-10 * scale) {
      throw DesignError("the pair (A, B) is not controllable: " + std::to_string(n - i - 1) + " of its " +
                        std::to_string(n) + " modes cannot be moved by the input");
    }
    chain *= h;
  }

  std::vector<double> real;
  Poles pairs;
  SplitPoles(poles, &real, &pairs);
  // w = e_n' p(H), one real factor or conjugate quadratic at a time
  Eigen::RowVectorXd w = Eigen::RowVectorXd::Zero(n);
  w(n - 1) = 1.0;
  for (double lambda : real) w = w * H - lambda * w;
  for (const auto& p : pairs) {
    const Eigen::RowVectorXd wH = w * H;
    w = wH * H - 2.0 * p.real() * wH + std::norm(p) * w;
  }
  const Eigen::RowVectorXd f = -w / chain;
  return f * T.transpose();
}

}  // namespace

bool IsControllable(const MatrixRef& A, const MatrixRef& B, double rel_tol) {
  const Eigen::Index n = A.rows();
  if (n == 0) return true;
  const Eigen::VectorXcd eig = Eigenvalues(A);
  const double scale = std::max({A.norm(), B.norm(), 1.0});
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::MatrixXcd M(n, n + B.cols());
    M.leftCols(n) = A.cast<std::complex<double>>() - eig(i) * Eigen::MatrixXcd::Identity(n, n);
    M.rightCols(B.cols()) = B.cast<std::complex<double>>();
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M);
    if (svd.singularValues()(n - 1) <= rel_tol * scale) return false;
  }
  return true;
}

Matrix PlacePoles(const MatrixRef& A, const MatrixRef& B, const Poles& poles) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n || B.cols() < 1) throw DesignError("A must be n×n and B n×m");
  if (static_cast<Eigen::Index>(poles.size()) != n) {
    throw DesignError("pole placement needs " + std::to_string(n) + " poles, got " + std::to_string(poles.size()));
  }
  if (B.cols() == 1) return PlaceSingleInput(A, B.col(0), poles);

  // multi input: one input direction g, u = g (f x)
  std::vector<Vector> directions;
  directions.push_back(Vector::Ones(B.cols()).normalized());
  for (Eigen::Index j = 0; j < B.cols(); ++j) directions.push_back(Vector::Unit(B.cols(), j));
  std::string last_error;
  for (const Vector& g : directions) {
    const Vector b = B * g;
    try {
      const Matrix f = PlaceSingleInput(A, b, poles);
      return g * f;
    } catch (const DesignError& e) {
      last_error = e.what();
    }
  }
  throw DesignError("no single input direction makes the pair controllable (" + last_error + ")");
}

}  // namespace twin::control
