#include "control/linalg.h"

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

namespace twin::control {

Eigen::VectorXcd Eigenvalues(const MatrixRef& M) {
  if (M.rows() == 0) return Eigen::VectorXcd();
  return Eigen::ComplexEigenSolver<Matrix>(M, false).eigenvalues();
}

Matrix Expm(const MatrixRef& M) { return Matrix(M).exp(); }

}  // namespace twin::control
