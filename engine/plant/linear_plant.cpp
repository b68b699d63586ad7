#include "engine/plant/linear_plant.h"

#include <cmath>
#include <cstdint>
#include <unsupported/Eigen/MatrixFunctions>

namespace twin::engine {
void ExpTimes(const Eigen::MatrixXd& Mh, Eigen::VectorXd& v) {
  if (Mh.rows() > kMaxStackExpDim) {
    v = Mh.exp() * v;
    return;
  }
  const StackMatrix M = Mh;
  const StackVector x = v;
  const StackVector y = M.exp() * x;
  v = y;
}

LinearPlant::LinearPlant(const control::PlantModel& model, const SineDisturbanceConfig* w_or_null,
                         const Eigen::VectorXd& x0, double divergence_norm)
    : n_(model.A.rows()), m_(model.B.cols()), divergence_norm_(divergence_norm) {
  const SineDisturbanceConfig w = w_or_null ? *w_or_null : SineDisturbanceConfig{};
  const Eigen::Index dim = n_ + m_ + 2;
  M_ = Eigen::MatrixXd::Zero(dim, dim);
  M_.topLeftCorner(n_, n_) = model.A;
  M_.block(0, n_, n_, m_) = model.B;
  if (model.D.size() > 0 && w_or_null) {
    Eigen::VectorXd amp = Eigen::VectorXd::Constant(model.D.cols(), w.amplitude.empty() ? 0.0 : w.amplitude[0]);
    for (size_t i = 0; i < w.amplitude.size() && i < static_cast<size_t>(amp.size()); ++i) amp(i) = w.amplitude[i];
    M_.block(0, n_ + m_, n_, 1) = model.D * amp;
  }
  M_(n_ + m_, n_ + m_ + 1) = w.frequency_rad_s;
  M_(n_ + m_ + 1, n_ + m_) = -w.frequency_rad_s;
  xi_ = Eigen::VectorXd::Zero(dim);
  xi_.head(n_) = x0;
  xi_(n_ + m_) = std::sin(w.phase_rad);
  xi_(n_ + m_ + 1) = std::cos(w.phase_rad);
  if (dim <= kMaxStackExpDim) kept_.resize(kKeptSlots);
}

void LinearPlant::AdvanceTo(Tick t_ns) {
  if (t_ns <= now_ || status_ != RunStatus::kOk) {
    now_ = std::max(now_, t_ns);
    return;
  }
  const Tick interval_ns = t_ns - now_;
  const double h = core::TicksToSeconds(interval_ns);
  if (M_.rows() > kMaxStackExpDim) {
    Mh_ = M_ * h;
    ExpTimes(Mh_, xi_);
  } else {
    // Fibonacci hashing: the product's top kKeptSlotBits bits
    KeptExponential& k =
        kept_[(static_cast<std::uint64_t>(interval_ns) * 0x9E3779B97F4A7C15ull) >> (64 - kKeptSlotBits)];
    const int n = static_cast<int>(M_.rows());
    if (k.interval_ns != interval_ns) {
      double Mh[kMaxStackExpDim * kMaxStackExpDim];
      for (int p = 0; p < n * n; ++p) Mh[p] = M_.data()[p] * h;  // M_ * h, entry by entry
      PadeExponential(n, Mh, k.E);
      k.interval_ns = interval_ns;
    }
    // ξ ← E ξ as Eigen's product of a dynamic matrix and a vector sums each entry
    // (GeneralMatrixVector.h): from +0, column by column, a product then its sum
    double y[kMaxStackExpDim] = {};
    for (int j = 0; j < n; ++j) {
      const double xj = xi_(j);
      for (int i = 0; i < n; ++i) y[i] = k.E[i + n * j] * xj + y[i];
    }
    for (int i = 0; i < n; ++i) xi_(i) = y[i];
  }
  now_ = t_ns;
  const auto x = xi_.head(n_);
  if (!x.allFinite() || x.norm() > divergence_norm_) {
    status_ = RunStatus::kDiverged;
    status_time_ = now_;
  }
}

}  // namespace twin::engine
