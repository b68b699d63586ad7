#include "engine/loop/kalman_velocity.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "control/discretize.h"
#include "control/riccati.h"

namespace twin::engine {

Eigen::Matrix4d ProcessNoise(const Eigen::MatrixXd& A, double period_s, const Eigen::Vector2d& accel_std) {
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(4, 2);
  E(2, 0) = 1;
  E(3, 1) = 1;
  const Eigen::MatrixXd G = control::InputIntegral(A, E, period_s);
  return G * accel_std.cwiseAbs2().asDiagonal() * G.transpose();
}

Eigen::Matrix<double, 4, 2> SteadyKalmanGain(const Eigen::Matrix4d& Abar, const Eigen::Matrix4d& Qd,
                                             const Eigen::Matrix2d& R) {
  Eigen::Matrix<double, 4, 2> H = Eigen::Matrix<double, 4, 2>::Zero();  // Hᵀ
  H(0, 0) = 1;
  H(1, 1) = 1;
  // the prior covariance: P = Ā P Āᵀ − Ā P Hᵀ (H P Hᵀ + R)⁻¹ H P Āᵀ + Q_d, the DARE of (Āᵀ, Hᵀ)
  const Eigen::Matrix4d P = control::SolveDare(Abar.transpose(), H, Qd, R);
  return P * H * (H.transpose() * P * H + R).inverse();
}

KalmanVelocity::KalmanVelocity(const control::Discretization& disc, const control::ExtendedSystem& ext,
                               const Eigen::Matrix4d& Qd, const Eigen::Vector2d& position_std)
    : disc_(disc), ext_(ext), Qd_(Qd), R_(position_std.cwiseAbs2().asDiagonal()) {}

KalmanVelocity::Fused KalmanVelocity::Start(std::int64_t j, const Eigen::Vector2d& y) const {
  Fused f;
  f.j = j;
  f.y = y;
  // positions as measured, velocities unknown: 1 m/s and 1 rad/s
  f.x << y, 0, 0;
  f.P = Eigen::Vector4d(R_(0, 0), R_(1, 1), 1.0, 1.0).asDiagonal();
  return f;
}

KalmanVelocity::Fused KalmanVelocity::Advance(const Fused& from, std::int64_t j, const Eigen::Vector2d& y,
                                              const control::InputLog& log) {
  const int need = ext_.N2 + 2;  // PredictState's inputs for one step
  Fused f;
  f.j = j;
  f.y = y;
  Eigen::VectorXd x = from.x;
  f.P = from.P;
  for (std::int64_t i = from.j; i < j; ++i) {
    x = control::PredictState(disc_, ext_, 1, x, log.Stacked(i + 2, need));
    f.P = disc_.Abar * f.P * disc_.Abar.transpose() + Qd_;
  }
  const Eigen::Matrix2d S = f.P.topLeftCorner<2, 2>() + R_;
  K_ = f.P.leftCols<2>() * S.inverse();
  f.x = x + K_ * (y - x.head<2>());
  Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity();
  IKH.leftCols<2>() -= K_;
  f.P = IKH * f.P * IKH.transpose() + K_ * R_ * K_.transpose();
  return f;
}

void KalmanVelocity::FuseOutOfOrder(std::int64_t j, const Eigen::Vector2d& y, const control::InputLog& log) {
  // the first kept measurement newer than s_j; the one before it is where the filter goes back to
  const auto later =
      std::upper_bound(history_.begin(), history_.end(), j, [](std::int64_t v, const Fused& f) { return v < f.j; });
  if (later != history_.begin() && std::prev(later)->j == j) return;  // fused already
  // older than every one kept: the filter starts at it, unless older ones have gone
  if (later == history_.begin() && trimmed_) {
    ++counts_.too_old;
    return;
  }
  std::vector<Fused> again;
  const Eigen::Matrix<double, 4, 2> gain = K_;
  try {
    again.push_back(later == history_.begin() ? Start(j, y) : Advance(*std::prev(later), j, y, log));
    for (auto it = later; it != history_.end(); ++it) again.push_back(Advance(again.back(), it->j, it->y, log));
  } catch (const std::out_of_range&) {
    K_ = gain;
    ++counts_.too_old;
    return;
  }
  const auto at = history_.erase(later, history_.end()) - history_.begin();
  history_.insert(history_.begin() + at, again.begin(), again.end());
  ++counts_.out_of_order;
  ++counts_.fused;
}

void KalmanVelocity::Fuse(std::int64_t j, const Eigen::VectorXd& measured, const control::InputLog& log) {
  const Eigen::Vector2d y = measured.head<2>();
  if (!history_.empty() && j <= history_.back().j) {
    FuseOutOfOrder(j, y, log);
  } else {
    ++counts_.fused;
    if (history_.empty()) {
      history_.push_back(Start(j, y));
    } else {
      try {
        history_.push_back(Advance(history_.back(), j, y, log));
      } catch (const std::out_of_range&) {
        ++counts_.restarts;
        K_.setZero();
        history_.clear();
        trimmed_ = true;
        history_.push_back(Start(j, y));
      }
    }
  }
  while (history_.front().j < history_.back().j - kHistoryPeriods) {
    history_.pop_front();
    trimmed_ = true;
  }
  estimate_ = history_.back().x;
}

}  // namespace twin::engine
