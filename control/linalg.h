// The matrix functions the design and the exact LTI plant share: eigenvalues of a
// general real matrix and the matrix exponential. Eigen's solvers are templates that
// each source using them compiles anew; behind these two calls they are compiled once.
#pragma once

#include "control/types.h"

namespace twin::control {

// eig(M), complex, in the order Eigen's ComplexEigenSolver (complex Schur) gives them
Eigen::VectorXcd Eigenvalues(const MatrixRef& M);

// e^M, by Eigen's MatrixFunctions (scaling and squaring with Padé approximants)
Matrix Expm(const MatrixRef& M);

}  // namespace twin::control
