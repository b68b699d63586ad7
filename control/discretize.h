// Zero-order-hold discretization of x' = A x + B u with a nominal
// controller-to-actuator delay (the paper's Assumption 1 and (9)):
//
//   x(s_{k+1}) = Abar x(s_k) + B1 u_{k-N2+1} + B2 u_{k-N2}                      (9)
//   Abar = e^{A Δ},  B1 = ∫_0^{N2Δ-τ̄ca} e^{Aθ} dθ B,  B2 = ∫_{N2Δ-τ̄ca}^{Δ} e^{Aθ} dθ B
//
// with (N2-1)Δ < τ̄ca ≤ N2Δ (5), or τ̄ca = 0 with N2 = 1 (Section VII-B, where B2 = 0).
// The integrals come from one augmented matrix exponential, exp([[A, B], [0, 0]] t).
// DeltaB1/DeltaB2 are the perturbations (29)-(30) of a delay uncertainty Δτ in (0, Δ].
// All times in seconds.
#pragma once

#include "control/types.h"

namespace twin::control {

struct Discretization {
  Matrix Abar;  // n×n, e^{AΔ}
  Matrix B1;    // n×m, input applied for the last N2Δ-τ̄ca of the period
  Matrix B2;    // n×m, input applied for the first Δ-(N2Δ-τ̄ca) of the period
};

// Γ(t) = ∫_0^t e^{Aθ} dθ B, for t ≥ 0.
Matrix InputIntegral(const MatrixRef& A, const MatrixRef& B, double t_s);

// Throws DesignError when period_s ≤ 0, N2 < 1 or τ̄ca is outside ((N2-1)Δ, N2Δ]
// (τ̄ca = 0 is accepted for N2 = 1).
Discretization Discretize(const MatrixRef& A, const MatrixRef& B, double period_s, double tau_ca_nominal_s, int N2);

struct DeltaB {
  Matrix DeltaB1;  // (29)
  Matrix DeltaB2;  // (30)
};

// (29)-(30) for one delay uncertainty 0 ≤ delta_tau_s ≤ Δ.
DeltaB DelayPerturbation(const MatrixRef& A, const MatrixRef& B, double period_s, double tau_ca_nominal_s, int N2,
                         double delta_tau_s);

// Checks (5); returns an empty string when valid, else the reason.
std::string CheckNominalDelay(double period_s, double tau_ca_nominal_s, int N2);

}  // namespace twin::control
