#include "control/sampled_controller.h"

#include <algorithm>
#include <cassert>

namespace twin::control {

SampledController::SampledController(ControlLaw law, const Design& design, int N1)
    : law_(law),
      disc_(design.disc),
      ext_(design.ext),
      K_(law == ControlLaw::kLqr ? design.K_lqr : design.K),
      n_(design.ext.n),
      m_(design.ext.m),
      history_(design.ext.history),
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
    // [u_{k-1}; u_{k-2}; ...], as long as the extended state or the prediction needs
    const int d = out.d;
    const int inputs = std::max(history_, ext_.N2 + d + 1);
    Vector history(inputs * m_);
    for (int i = 0; i < inputs; ++i) history.segment(i * m_, m_) = Input(k - 1 - i);
    // (13) from x(s_j) to x̂(s_{k-1}); the non-predictive law uses x(s_j) as it is
    const Vector x = law_ == ControlLaw::kPredictor ? PredictState(disc_, ext_, d, newest->x, history) : newest->x;
    out.x_used = x;
    Vector z(n_ + history_ * m_);
    z.head(n_) = x;
    z.tail(history_ * m_) = history.head(history_ * m_);
    out.u = K_ * z;
  }
  inputs_.push_back(out.u);
  return out;
}

}  // namespace twin::control
