// Discrete Lyapunov equation of Theorem 1:
//   F' P F - P = -Q,  F = 𝒜 + 𝓑K Schur, Q = ε I in (12).
// Solved by the doubling iteration P <- P + F_j' P F_j, F_{j+1} = F_j², which sums
// Σ_i (F')^i Q F^i in log2 of the steps. Throws DesignError when F is not Schur.
#pragma once

#include "control/types.h"

namespace twin::control {

double SpectralRadius(const MatrixRef& F);

Matrix SolveDiscreteLyapunov(const MatrixRef& F, const MatrixRef& Q);

// ‖F'PF - P + Q‖ / (‖Q‖ + ‖P‖)
double DiscreteLyapunovResidual(const MatrixRef& F, const MatrixRef& Q, const MatrixRef& P);

}  // namespace twin::control
