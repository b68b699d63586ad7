#include "control/sampled_controller.h"

#include <cassert>

namespace twin::control {

SampledController::SampledController(ControlLaw law, const Design& design, int N1)
    : law_(law),
      disc_(design.disc),
      K_(law == ControlLaw::kLqr ? design.K_lqr : design.K),
      n_(design.ext.n),
      m_(design.ext.m),
      history_(design.ext.history),
      N2_(design.ext.N2),
      N1_(N1) {
  if (law == ControlLaw::kLqr && design.K_lqr.size() == 0) throw DesignError("the LQR law needs a baseline gain");
}

Vector SampledController::Input(std::int64_t i) const {
  if (i < 0) return Vector::Zero(m_);
  assert(i < static_cast<std::int64_t>(inputs_.size()));
  return inputs_[static_cast<size_t>(i)];
}

ControlUpdate SampledController::Update(std::int64_t k, const Measurement* newest) {
  assert(k == static_cast<std::int64_t>(inputs_.size()));
  ControlUpdate out;
  if (!newest) {
    ++without_measurement_;
    out.u = Vector::Zero(m_);
    inputs_.push_back(out.u);
    return out;
  }
  assert(newest->k < k);
  out.d = static_cast<int>(k - 1 - newest->k);
  out.beyond_N1 = out.d > N1_ - 1;
  if (out.beyond_N1) ++beyond_N1_;

  if (law_ == ControlLaw::kLqr) {
    out.x_used = newest->x;
    out.u = K_ * newest->x;
  } else {
    Vector x = newest->x;
    if (law_ == ControlLaw::kPredictor) {
      // (9) forward from s_j to s_{k-1}: x(s_{i+1}) = Abar x(s_i) + B1 u_{i-N2+1} + B2 u_{i-N2}
      for (std::int64_t i = newest->k; i < k - 1; ++i) {
        x = disc_.Abar * x + disc_.B1 * Input(i - N2_ + 1) + disc_.B2 * Input(i - N2_);
      }
    }
    out.x_used = x;
    Vector z(n_ + history_ * m_);
    z.head(n_) = x;
    for (int i = 0; i < history_; ++i) z.segment(n_ + i * m_, m_) = Input(k - 1 - i);
    out.u = K_ * z;
  }
  inputs_.push_back(out.u);
  return out;
}

}  // namespace twin::control
