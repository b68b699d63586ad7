#include "control/design.h"

#include <string>

#include "control/hinf.h"
#include "control/linalg.h"
#include "control/reduced_design.h"
#include "control/riccati.h"

namespace twin::control {

PlantModel CartPendulumModel(double lmg_over_J, double ml_over_J) {
  PlantModel p;
  p.A = Matrix::Zero(4, 4);
  p.A(0, 2) = 1;
  p.A(1, 3) = 1;
  p.A(3, 1) = lmg_over_J;
  p.B = Matrix::Zero(4, 1);
  p.B(2, 0) = 1;
  p.B(3, 0) = ml_over_J;
  return p;
}

namespace {

// the gain K of (42) on the extended system, by the specified method
void DesignGain(const DesignSpec& spec, const Matrix& Bbar, Design& out) {
  const ControllerSpec& c = spec.controller;
  const int dim = out.ext.dim();
  switch (c.method) {
    case GainMethod::kPoles:
      if (static_cast<int>(c.poles.size()) != dim) {
        throw DesignError("controller.poles: the extended state has dimension " + std::to_string(dim) + " (n = " +
                          std::to_string(out.ext.n) + " plus " + std::to_string(out.ext.history) + " inputs), so " +
                          std::to_string(dim) + " poles are needed, got " + std::to_string(c.poles.size()));
      }
      out.K = PlacePoles(out.ext.A, out.ext.B, c.poles);
      break;
    case GainMethod::kGain:
      if (c.gain.rows() != out.ext.m || c.gain.cols() != dim) {
        throw DesignError("controller.gain must be " + std::to_string(out.ext.m) + "×" + std::to_string(dim) +
                          " (inputs × extended state), got " + std::to_string(c.gain.rows()) + "×" +
                          std::to_string(c.gain.cols()));
      }
      out.K = c.gain;
      break;
    case GainMethod::kDlqr:
      if (c.Q.rows() != dim || c.R.rows() != out.ext.m) {
        throw DesignError("controller.Q must be " + std::to_string(dim) + "×" + std::to_string(dim) +
                          " and controller.R " + std::to_string(out.ext.m) + "×" + std::to_string(out.ext.m));
      }
      out.K = DiscreteLqr(out.ext.A, out.ext.B, c.Q, c.R).K;
      break;
    case GainMethod::kHinf: {
      if (c.Q.rows() != dim || c.R.rows() != out.ext.m) {
        throw DesignError("controller.Q must be " + std::to_string(dim) + "×" + std::to_string(dim) +
                          " and controller.R " + std::to_string(out.ext.m) + "×" + std::to_string(out.ext.m));
      }
      const Matrix E = ExtendedDisturbance(spec.plant.A, spec.plant.B, spec.plant.D, spec.sampling.period_s, dim);
      const HinfResult h = DesignHinf(out.ext.A, out.ext.B, E, c.Q, c.R, c.gamma_factor);
      out.K = h.gain.K;
      out.hinf_gamma_star = h.gamma_star;
      out.hinf_gamma = h.gain.gamma;
      break;
    }
    case GainMethod::kReduced:
      if (static_cast<int>(c.poles.size()) != out.ext.n) {
        throw DesignError("controller.poles: the reduced design (Remark 4) needs " + std::to_string(out.ext.n) +
                          " poles, got " + std::to_string(c.poles.size()));
      }
      out.Kz = PlacePoles(out.disc.Abar, Bbar, c.poles);
      out.K = ReducedToExtendedGain(out.disc, out.ext, out.Kz);
      break;
  }
}

// the continuous LQR baseline (96) and its closed-loop eigenvalues
void DesignBaseline(const DesignSpec& spec, Design& out) {
  const PlantModel& model = spec.baseline.model;
  try {
    out.K_lqr = spec.baseline.gain.size() > 0 ? spec.baseline.gain
                                              : ContinuousLqr(model.A, model.B, spec.baseline.Q, spec.baseline.R).K;
  } catch (const DesignError& e) {
    throw DesignError(e.what(), DesignError::Part::kBaseline);
  }
  if (out.K_lqr.rows() != spec.plant.B.cols() || out.K_lqr.cols() != spec.plant.A.rows()) {
    throw DesignError(
        "the baseline gain must be " + std::to_string(spec.plant.B.cols()) + "×" + std::to_string(spec.plant.A.rows()),
        DesignError::Part::kBaseline);
  }
  out.lqr_closed_loop_eigenvalues = Eigenvalues(model.A + model.B * out.K_lqr);
}

}  // namespace

Design DesignController(const DesignSpec& spec) {
  const SamplingSpec& s = spec.sampling;
  Design out;
  try {
    out.disc = Discretize(spec.plant.A, spec.plant.B, s.period_s, s.tau_ca_nominal_s, s.N2);
    out.ext = BuildExtendedSystem(out.disc, s.N1, s.N2, s.short_tail);
  } catch (const DesignError& e) {
    throw DesignError(e.what(), DesignError::Part::kSampling);
  }

  // Assumption 1: (Abar, Abar^{-N2+1} B1 + Abar^{-N2} B2) = (Abar, Abar Bbar) controllable
  const Matrix Bbar = ReducedInputMatrix(out.disc, s.N2);
  out.controllable = IsControllable(out.disc.Abar, out.disc.Abar * Bbar);
  if (!out.controllable) {
    throw DesignError(
        "Assumption 1 fails: the pair (Abar, Abar^{-N2+1} B1 + Abar^{-N2} B2) is not controllable, "
        "so no gain can stabilize the extended system (10)",
        DesignError::Part::kPlant);
  }
  DesignGain(spec, Bbar, out);
  for (int d = 0; d <= s.N1; ++d) out.K_d.push_back(DStepGain(out.disc, out.ext, out.K, d));
  out.closed_loop_eigenvalues = Eigenvalues(out.ext.A + out.ext.B * out.K);
  if (spec.baseline.enabled) DesignBaseline(spec, out);

  try {
    out.bounds = ComputeTheorem1(spec.plant.A, spec.plant.B, out.disc, out.ext, out.K, s.period_s, s.N1,
                                 spec.analysis.epsilon, spec.analysis.gamma);
  } catch (const DesignError& e) {
    if (e.part() == DesignError::Part::kAnalysis) throw;
    out.bounds_error = e.what();
  }
  return out;
}

bool LengthenDelayBound(DesignSpec& spec, int N1) {
  const int added = N1 - spec.sampling.N1;
  if (added <= 0 || spec.controller.method == GainMethod::kGain) return false;
  spec.sampling.N1 = N1;
  ControllerSpec& c = spec.controller;
  const Eigen::Index inputs = added * spec.plant.B.cols();
  switch (c.method) {
    case GainMethod::kPoles: c.poles.resize(c.poles.size() + inputs, 0.0); break;
    case GainMethod::kDlqr:
    case GainMethod::kHinf: {
      Matrix Q = Matrix::Zero(c.Q.rows() + inputs, c.Q.cols() + inputs);
      Q.topLeftCorner(c.Q.rows(), c.Q.cols()) = c.Q;
      c.Q = Q;
      break;
    }
    case GainMethod::kReduced:  // Remark 4: n poles whatever N1
    case GainMethod::kGain: break;
  }
  return true;
}

}  // namespace twin::control
