// One call that turns a plant, the sampling/delay parameters and a gain specification
// into everything the predictor-based controller (13)+(42) and its analysis need:
// the discretization (Assumption 1), the extended system (10), the gain K of (42)
// with the equivalent d-step gains (88)/(94), the closed-loop eigenvalues, the
// continuous LQR baseline (96) and Theorem 1's Θ, α, β, μ*.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "control/discretize.h"
#include "control/extended_system.h"
#include "control/pole_placement.h"
#include "control/stability_bounds.h"
#include "engine/core/fields.h"

namespace twin::control {

struct PlantModel {
  Matrix A;  // n×n
  Matrix B;  // n×m
  Matrix D;  // n×p disturbance input of (73); empty when absent
};

// (90): x = [α, θ, α', θ'], θ'' = (lmg/J) θ + (ml/J) u, u the cart acceleration
PlantModel CartPendulumModel(double lmg_over_J, double ml_over_J);

struct SamplingSpec {
  double period_s = 0.02;         // Δ
  int N1 = 2;                     // (3): τsc(k) ≤ N1 Δ
  int N2 = 1;                     // (5)
  double tau_ca_nominal_s = 0.0;  // τ̄ca
  bool short_tail = false;        // Remark 9: drop u_{k-N1-N2-1} from z_k

  template <class V>
  void Fields(V& v) {
    v.Required("period_s", period_s, core::Positive(), "sampling period Δ, s (at most 1e6)");
    v.Required("N1", N1, core::Between(1, 50), "(3): τsc(k) ≤ N1 Δ");
    v.Required("N2", N2, core::Between(1, 50), "(5): the bound of τca in periods");
    v.Required("tau_ca_nominal_s", tau_ca_nominal_s, core::NonNegative(), "τ̄ca of (4), s");
    v.Field("short_tail", short_tail, "Remark 9: leave u_{k-N1-N2-1} out of z_k");
  }
  std::optional<core::Problem> Validate() const {
    if (period_s > 1e6) return core::Problem{"period_s", "must be at most 1e6 s (times are whole nanoseconds)"};
    if (std::string why = CheckNominalDelay(period_s, tau_ca_nominal_s, N2); !why.empty())
      return core::Problem{"tau_ca_nominal_s", why};
    return std::nullopt;
  }
};

enum class GainMethod {
  kPoles,    // place eig(𝒜 + 𝓑K) at `poles` (dimension of z_k)
  kGain,     // use `gain` as printed, e.g. (87)
  kDlqr,     // discrete LQR on (𝒜, 𝓑) with weights Q (on z_k) and R
  kReduced,  // Remark 4: place eig(Abar + Bbar K_z) at `poles` (n of them)
  kHinf,     // H∞ on (𝒜, 𝓑, 𝓔) with weights Q, R at gamma_factor · γ* (hinf.h)
};

struct ControllerSpec {
  GainMethod method = GainMethod::kPoles;
  Poles poles;  // z-plane
  Matrix gain;  // m×dim(z)
  Matrix Q, R;
  double gamma_factor = 1.1;  // kHinf: the design's γ over γ*
};

struct BaselineSpec {
  bool enabled = false;
  PlantModel model;  // design model of the baseline (may differ from the plant)
  Matrix Q, R;       // continuous LQR weights
  Matrix gain;       // explicit gain instead of Q/R when non-empty
};

struct AnalysisSpec {
  double epsilon = 1.0;  // (12)
  double gamma = 0.05;   // (69)

  template <class V>
  void Fields(V& v) {
    v.Field("epsilon", epsilon, core::Positive(), "ε of (12)");
    v.Field("gamma", gamma, core::Positive(), "γ of (69)");
  }
};

struct DesignSpec {
  PlantModel plant;
  SamplingSpec sampling;
  ControllerSpec controller;
  BaselineSpec baseline;
  AnalysisSpec analysis;
};

struct Design {
  Discretization disc;
  ExtendedSystem ext;
  bool controllable = false;                     // Assumption 1
  Matrix K;                                      // u_{k+1} = K ẑ_k  (42)
  std::vector<Matrix> K_d;                       // d = 0..N1: u_{k+1} = K_d [x(s_{k-d}); u_k; ...]
  Eigen::VectorXcd closed_loop_eigenvalues;      // eig(𝒜 + 𝓑K)
  Matrix Kz;                                     // Remark 4 gain, when method is kReduced
  double hinf_gamma_star = 0, hinf_gamma = 0;    // kHinf: γ* and the design's γ
  Matrix K_lqr;                                  // u = K_lqr x, when the baseline is enabled
  Eigen::VectorXcd lqr_closed_loop_eigenvalues;  // eig(A + B K_lqr), continuous
  std::optional<Theorem1Bounds> bounds;          // absent when 𝒜 + 𝓑K is not Schur
  std::string bounds_error;                      // why bounds are absent
};

// Throws DesignError for a user's mistake: an uncontrollable pair (Assumption 1),
// wrong pole count, a gain of the wrong size, a delay outside (5).
Design DesignController(const DesignSpec& spec);

// Raises the τsc bound to N1 periods (5) when it is below, for a redesign at a longer delay: z_k (10)
// gains m inputs a period, so poles are padded with zeros (as deadbeat input states) and Q with zero
// rows and columns. A fixed gain (kGain) fits one N1 only and is left as it is; returns whether N1 changed.
bool LengthenDelayBound(DesignSpec& spec, int N1);

}  // namespace twin::control
