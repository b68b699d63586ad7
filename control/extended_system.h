// The extended system (10) and the state prediction (13).
//
//   z_k = [x(s_k); u_k; u_{k-1}; ...; u_{k-H+1}]                               (50)
//   z_{k+1} = 𝒜 z_k + 𝓑 u_{k+1}                                                (10)
//
// with H = N1 + N2 + 2 inputs in the history (the paper's (50)), or H = N1 + N2 + 1
// with the shortened tail of Remark 9 (the input u_{k-N1-N2-1} only matters when the
// delay uncertainty pushes a command past s_{k+1}, case (25)).
//
// The prediction (13) computes x̂(s_k) from the newest measurement x(s_{k-d}),
// 0 ≤ d ≤ N1, and the input history; (42) applies u_{k+1} = K ẑ_k. The d-step gain
// K_d acts directly on [x(s_{k-d}); u_k; ...; u_{k-H+1}], as printed in (88) and (94).
#pragma once

#include <vector>

#include "control/discretize.h"

namespace twin::control {

int HistoryLength(int N1, int N2, bool short_tail);

struct ExtendedSystem {
  Matrix A;         // 𝒜, (n + H m)×(n + H m)
  Matrix B;         // 𝓑, (n + H m)×m
  int n = 0;        // plant states
  int m = 0;        // inputs
  int history = 0;  // H, inputs in z_k
  int N2 = 1;
  int dim() const { return n + history * m; }
};

// Throws DesignError when N1 < 1, N2 < 1.
ExtendedSystem BuildExtendedSystem(const Discretization& disc, int N1, int N2, bool short_tail);

// x̂(s_k) = Phi x(s_{k-d}) + Psi [u_k; ...; u_{k-H+1}], equation (13).
struct PredictionMap {
  Matrix Phi;  // n×n, Abar^d
  Matrix Psi;  // n×(H m)
};
// Throws DesignError when d is outside [0, H-1-N2].
PredictionMap Prediction(const Discretization& disc, const ExtendedSystem& ext, int d);

// The iteration listed before (13): d one-step predictions. `history` holds
// u_k, u_{k-1}, ... stacked, at least N2 + d + 1 of them (the extended state's H, or
// a longer log for a measurement older than (3) allows). Equal to Prediction(...)
// applied when d fits the extended state. Throws DesignError when history is short.
Vector PredictState(const Discretization& disc, const ExtendedSystem& ext, int d, const VectorRef& x_measured,
                    const VectorRef& history);

// z = [x; the first H inputs of `history`], the extended state (50).
Vector ExtendedState(const ExtendedSystem& ext, const VectorRef& x, const VectorRef& history);
// the same into `z`, whose storage is reused when it has the size already
void ExtendedStateInto(const ExtendedSystem& ext, const VectorRef& x, const VectorRef& history, Vector& z);

// K_d = [K_x Phi, K_u + K_x Psi]: the gain of (42) composed with (13) for d steps.
Matrix DStepGain(const Discretization& disc, const ExtendedSystem& ext, const MatrixRef& K, int d);

}  // namespace twin::control
