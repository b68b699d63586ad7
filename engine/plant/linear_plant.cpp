#include "engine/plant/linear_plant.h"

#include <cmath>
#include <cstdint>

#include "control/linalg.h"

namespace twin::engine {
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
}

void LinearPlant::AdvanceTo(Tick t_ns) {
  if (t_ns <= now_ || status_ != RunStatus::kOk) {
    now_ = std::max(now_, t_ns);
    return;
  }
  const Eigen::VectorXd next = control::Expm(M_ * core::TicksToSeconds(t_ns - now_)) * xi_;
  xi_ = next;
  now_ = t_ns;
  const auto x = xi_.head(n_);
  if (!x.allFinite() || x.norm() > divergence_norm_) {
    status_ = RunStatus::kDiverged;
    status_time_ = now_;
  }
}

std::unique_ptr<Plant> LtiPlantConfig::Make(const ActuatorConfig&, const DisturbanceConfig& disturbance,
                                            const PlantRunOptions& options) const {
  return std::make_unique<LinearPlant>(model, disturbance.sine_w(), options.x0, options.divergence_norm);
}

}  // namespace twin::engine
