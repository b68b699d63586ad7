#include "engine/scene/scene_design.h"

#include <cmath>
#include <complex>
#include <string>
#include <variant>

namespace twin::engine {

namespace {

using control::Matrix;

// a square weight from a full matrix or the list of its diagonal
Matrix Weight(const SceneNode& root, const std::string& key, const Matrix& M, Eigen::Index size) {
  if (M.rows() == 1 && M.cols() == size && size > 1) return Matrix(M.row(0).transpose().asDiagonal());
  if (M.rows() == size && M.cols() == size) return M;
  const std::string n = std::to_string(size);
  YamlReader::FailAt(root, key, "expected a " + n + "×" + n + " matrix or a list of its " + n + " diagonal entries");
}

control::Poles ZPlanePoles(const SceneNode& root, const PolesDesign& d, double period_s) {
  const bool continuous = !d.poles_s.empty();
  control::Poles out;
  for (std::complex<double> p : continuous ? d.poles_s : d.poles) {
    if (continuous) p = std::exp(p * period_s);
    if (!(std::abs(p) < 1.0)) {
      YamlReader::FailAt(root, continuous ? "controller.poles_s" : "controller.poles",
                         "a discrete-time pole must lie inside the unit circle (|z| < 1)");
    }
    out.push_back(p);
  }
  return out;
}

// the controller section's design into the ControllerSpec, one overload a kind (a kind
// added to ControllerSection without one does not compile)
struct ResolveDesign {
  const SceneNode& root;
  const control::DesignSpec& design;
  control::ControllerSpec& c;

  void operator()(const ReducedDesign& d) const {
    c.method = control::GainMethod::kReduced;
    c.poles = ZPlanePoles(root, d, design.sampling.period_s);
  }
  void operator()(const PolesDesign& d) const {
    c.method = control::GainMethod::kPoles;
    c.poles = ZPlanePoles(root, d, design.sampling.period_s);
  }
  void operator()(const GainDesign& d) const {
    c.method = control::GainMethod::kGain;
    c.gain = d.gain;
  }
  void operator()(const DlqrDesign& d) const {
    c.method = control::GainMethod::kDlqr;
    Weights(d.Q, d.R);
  }
  void operator()(const HinfDesign& d) const {
    c.method = control::GainMethod::kHinf;
    c.gamma_factor = d.gamma_factor;
    Weights(d.Q, d.R);
  }
  // Q on z_k, R on u
  void Weights(const Matrix& Q, const Matrix& R) const {
    const control::SamplingSpec& sp = design.sampling;
    const Eigen::Index m = design.plant.B.cols();
    const Eigen::Index dim = design.plant.A.rows() + m * control::HistoryLength(sp.N1, sp.N2, sp.short_tail);
    c.Q = Weight(root, "controller.Q", Q, dim);
    c.R = Weight(root, "controller.R", R, m);
  }
};

}  // namespace

void ResolveController(Scene& s, const SceneNode& root) {
  std::visit(ResolveDesign{root, s.design, s.design.controller}, s.controller);
}

void ResolveBaseline(Scene& s, const SceneNode& root) {
  control::BaselineSpec& b = s.design.baseline;
  const auto* lqr = std::get_if<LqrBaseline>(&s.baseline);
  b.enabled = lqr != nullptr;
  if (!lqr) return;
  b.model = s.design.plant;
  if (lqr->model) {
    const BaselineModel& m = *lqr->model;
    if (s.cart_pendulum()) {
      if (m.A.size() > 0 || m.B.size() > 0)
        YamlReader::FailAt(root, "baseline.model", "the cart-pendulum's baseline model is {lmg_over_J, ml_over_J}");
      if (!m.lmg_over_J) YamlReader::FailAt(root, "baseline.model", "missing required key 'lmg_over_J'");
      if (!m.ml_over_J) YamlReader::FailAt(root, "baseline.model", "missing required key 'ml_over_J'");
      // the design-model error applies to the baseline's own model too
      const CartPendulumParams& p = *s.cart_pendulum();
      b.model = control::CartPendulumModel(*m.lmg_over_J * p.design_lmg_over_J_factor,
                                           *m.ml_over_J * p.design_ml_over_J_factor);
    } else {
      if (m.lmg_over_J || m.ml_over_J)
        YamlReader::FailAt(root, "baseline.model", "an LTI plant's baseline model is {A, B}");
      if (m.A.rows() != m.A.cols() || m.A.rows() == 0) YamlReader::FailAt(root, "baseline.model.A", "A must be square");
      if (m.B.rows() != m.A.rows()) YamlReader::FailAt(root, "baseline.model.B", "B must have as many rows as A");
      b.model = {m.A, m.B, Matrix()};
    }
  }
  const Eigen::Index n = s.design.plant.A.rows(), m = s.design.plant.B.cols();
  if (lqr->gain.size() > 0) {
    if (lqr->gain.rows() != m || lqr->gain.cols() != n) {
      YamlReader::FailAt(root, "baseline.gain", "expected a " + std::to_string(m) + "×" + std::to_string(n) + " gain");
    }
    b.gain = lqr->gain;
    return;
  }
  b.Q = Weight(root, "baseline.Q", lqr->Q, n);
  b.R = Weight(root, "baseline.R", lqr->R, m);
}

}  // namespace twin::engine
