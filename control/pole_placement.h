// Controllability and eigenvalue assignment for x_{k+1} = A x_k + B u_k, u = K x,
// so that eig(A + B K) equals the requested poles (the design of (11)).
//
// Single input: the pair is reduced by orthogonal similarity to controller-Hessenberg
// form (T' A T = H upper Hessenberg, T' b = β e1). Its controllability matrix is then
// upper triangular, so Ackermann's formula needs no inverse:
//   K = -(e_n' p(H)) / (β Π h_{i+1,i}) T',   p(λ) = Π (λ - λ_i).
// A vanishing subdiagonal h_{i+1,i} means an uncontrollable pair (DesignError).
// Multi input: K = g f with a fixed input direction g for which (A, B g) is
// controllable (needs A + B·0 cyclic, true for the plants here); f as above.
#pragma once

#include <complex>
#include <vector>

#include "control/types.h"

namespace twin::control {

using Poles = std::vector<std::complex<double>>;

// PBH test: rank [A - λI, B] = n at every eigenvalue λ of A, with a relative tolerance.
bool IsControllable(const MatrixRef& A, const MatrixRef& B, double rel_tol = 1e-9);

// Throws DesignError when the pair is uncontrollable, the pole count is not A.rows(),
// or complex poles do not come in conjugate pairs.
Matrix PlacePoles(const MatrixRef& A, const MatrixRef& B, const Poles& poles);

}  // namespace twin::control
