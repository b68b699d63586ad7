#include "control/controller.h"

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace twin::control {

const double* InputLog::Held(std::int64_t i) const {
  if (i < first_ || i >= size())
    throw std::out_of_range("input u_" + std::to_string(i) + " is not in the log (it holds u_" +
                            std::to_string(first_) + " to u_" + std::to_string(size() - 1) + ")");
  return values_.data() + (i - first_) * m_;
}

void InputLog::CopyTo(std::int64_t i, double* out) const {
  if (i < 0)
    std::fill_n(out, m_, 0.0);
  else
    std::copy_n(Held(i), m_, out);
}

Vector InputLog::At(std::int64_t i) const {
  Vector u(m_);
  CopyTo(i, u.data());
  return u;
}

Vector InputLog::Stacked(std::int64_t k, int count) const {
  Vector out;
  StackInto(k, count, out);
  return out;
}

void InputLog::StackInto(std::int64_t k, int count, Vector& out) const {
  out.resize(static_cast<Eigen::Index>(count) * m_);
  for (int i = 0; i < count; ++i) CopyTo(k - 1 - i, out.data() + static_cast<std::ptrdiff_t>(i) * m_);
}

void InputLog::Push(const Vector& u) {
  assert(u.size() == m_);
  values_.insert(values_.end(), u.data(), u.data() + m_);
}

void InputLog::ForgetBefore(std::int64_t before) {
  const std::int64_t drop = std::min(before, size()) - first_;
  // in batches: only when at least as many can go as must stay
  if (drop <= 0 || drop < stored() - drop) return;
  values_.erase(values_.begin(), values_.begin() + drop * m_);
  first_ += drop;
}

std::int64_t Lookback(const ExtendedSystem& ext) { return ext.history + ext.N2 + 1; }

SampledController::SampledController(std::unique_ptr<ControllerLaw> law, int m, int N1, std::int64_t lookback)
    : law_(std::move(law)), m_(m), N1_(N1), lookback_(lookback), log_(m) {}

ControlUpdate SampledController::Update(std::int64_t k, const Measurement* newest) {
  assert(k == log_.size());
  ControlUpdate out;
  if (!newest) {
    ++without_measurement_;
    out.u = law_->WithoutMeasurement(k, m_);
    log_.Push(out.u);
    return out;
  }
  assert(newest->k < k);
  // older than the inputs held (out of order, and not retained): the newest used instead
  const std::int64_t first_read = std::max<std::int64_t>(0, std::min(k, newest->k) - lookback_);
  if (newest->k < newest_j_ && first_read < log_.size() - log_.stored()) {
    ++too_old_;
    newest = &newest_used_;
  }
  if (newest->k >= newest_j_) {
    newest_j_ = newest->k;
    if (newest != &newest_used_) newest_used_ = *newest;
  }
  out.used = newest;
  out.d = static_cast<int>(k - 1 - newest->k);
  out.beyond_N1 = out.d > N1_ - 1;
  if (out.beyond_N1) ++beyond_N1_;
  LawOutput law = law_->Compute(k, out.d, newest->x, log_);
  out.u = std::move(law.u);
  out.x_used = std::move(law.x_used);
  log_.Push(out.u);
  // the next update reads from min(k + 1, j') - lookback on, with j' this j again, one
  // newer, or one as old as Retain's
  const std::int64_t oldest = retain_j_ >= 0 ? std::min(newest->k, retain_j_) : newest->k;
  log_.ForgetBefore(std::min(k + 1, oldest) - lookback_);
  return out;
}

}  // namespace twin::control
