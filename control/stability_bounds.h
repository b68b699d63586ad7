// Theorem 1's quantities for a designed gain K (all norms are spectral 2-norms):
//
//   P       (12)  (𝒜+𝓑K)' P (𝒜+𝓑K) - P = -ε I
//   Θ       (56)  2√2 (‖Abar‖^dmax - 1)/(‖Abar‖ - 1) e^{‖A‖Δ} ‖B‖   (2√2 dmax e^{‖A‖Δ}‖B‖ if ‖Abar‖ = 1)
//                 with dmax the longest prediction (13). (57) prints dmax = N1; at the
//                 update instant s_{k+1}, Lemma 1 guarantees x(s_{k+1-N1}), so x̂(s_k)
//                 needs at most dmax = N1 - 1 steps. The paper's Θ = 0.3121 of Section VI
//                 is this value; ComputeTheorem1 uses dmax = N1 - 1 and also reports (57).
//   α       (66)  (8 e^{2‖A‖Δ}‖B‖² + ‖𝓑K‖²Θ² + 4√2 ‖𝓑K‖ e^{‖A‖Δ}‖B‖ Θ) ‖P‖
//   β       (67)  (4√2 ‖𝒜+𝓑K‖ e^{‖A‖Δ}‖B‖ + 2 ‖𝒜+𝓑K‖ ‖𝓑K‖ Θ) ‖P‖
//   μ*      (69)  min{ (√(β² + 4α(ε-γ)) - β) / (2α), Δ }   [s]
//   M, η    (72)  √(λmax(P)/λmin(P)),  √(1 - γ/λmax(P))
//
// Throws DesignError when 𝒜+𝓑K is not Schur or γ is outside (0, min{λmax(P), ε}).
#pragma once

#include "control/extended_system.h"

namespace twin::control {

double Theta(const MatrixRef& A, const MatrixRef& B, const MatrixRef& Abar, double period_s, int dmax);

struct Theorem1Bounds {
  Matrix P;
  double Theta = 0;           // (56) with dmax = N1 - 1, used for α, β, μ*
  double Theta_eq57 = 0;      // (57) as printed, dmax = N1
  double mu_star_eq57_s = 0;  // μ* with Θ of (57)
  double alpha = 0;
  double beta = 0;
  double mu_star_s = 0;
  double lambda_max_P = 0;
  double lambda_min_P = 0;
  double M = 0;
  double eta = 0;
};

Theorem1Bounds ComputeTheorem1(const MatrixRef& A, const MatrixRef& B, const Discretization& disc,
                               const ExtendedSystem& ext, const MatrixRef& K, double period_s, int N1, double epsilon,
                               double gamma);

}  // namespace twin::control
