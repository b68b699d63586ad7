#include "control/controller.h"

#include <cassert>

namespace twin::control {

Vector InputLog::At(std::int64_t i) const {
  if (i < 0) return Vector::Zero(m_);
  assert(i < size());
  return inputs_[static_cast<size_t>(i)];
}

Vector InputLog::Stacked(std::int64_t k, int count) const {
  Vector out(static_cast<Eigen::Index>(count) * m_);
  for (int i = 0; i < count; ++i) out.segment(static_cast<Eigen::Index>(i) * m_, m_) = At(k - 1 - i);
  return out;
}

SampledController::SampledController(std::unique_ptr<ControllerLaw> law, int m, int N1)
    : law_(std::move(law)), m_(m), N1_(N1), log_(m) {}

ControlUpdate SampledController::Update(std::int64_t k, const Measurement* newest) {
  assert(k == log_.size());
  ControlUpdate out;
  if (!newest) {
    ++without_measurement_;
    out.u = Vector::Zero(m_);
    log_.Push(out.u);
    return out;
  }
  assert(newest->k < k);
  out.d = static_cast<int>(k - 1 - newest->k);
  out.beyond_N1 = out.d > N1_ - 1;
  if (out.beyond_N1) ++beyond_N1_;
  LawOutput law = law_->Compute(k, out.d, newest->x, log_);
  out.u = std::move(law.u);
  out.x_used = std::move(law.x_used);
  log_.Push(out.u);
  return out;
}

}  // namespace twin::control
