// sensing.velocity: kalman — the controller's discrete Kalman filter on the design
// model, which uses only the measured positions. Each accepted measurement x(s_j) is
// fused when it arrives. One newer than the filter's newest s_i advances the filter from
// s_i to s_j period by period with the inputs the controller sent, as the prediction
// (13) applies them (the discretization (9) with τ̄ca),
//   x̂⁻ = Ā x̂ + (the inputs' terms of (13), d = 1),  P⁻ = Ā P Āᵀ + Q_d,
// and updates it with the positions y_j = [α, θ](s_j):
//   K = P⁻Hᵀ (H P⁻Hᵀ + R)⁻¹,  x̂ = x̂⁻ + K (y_j − H x̂⁻),  P = (I − KH) P⁻ (I − KH)ᵀ + K R Kᵀ,
// with H = [I₂ 0], R = diag(position_std²) and Q_d = Γ diag(accel_std²) Γᵀ, Γ the
// integral over a period of e^{As} for accelerations of α and θ held over it (a
// disturbance held per period, as the bench's random force is). One older than s_i
// (receiver: accept_all) is fused in its place in time: the filter goes back to the
// fused measurement before s_j, is updated with y_j, and fuses the newer ones again, so
// that the estimate is the one the measurements would have given in time order. The
// fused measurements are kept back to kHistoryPeriods before the newest; one older than
// that, or whose inputs the controller no longer holds, is left out and counted. One
// older than the first fused, while that is kept, becomes the filter's start. The
// controller acts on x̂ of the newest fused s_i in place of the measurement.
// Timing: per period advanced one 4×4 prediction and covariance step; per measurement
// one 2×2 solve, and those of the newer ones again for one out of order.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <deque>

#include "control/controller.h"
#include "control/extended_system.h"

namespace twin::engine {

struct KalmanConfig;

// Q_d for accelerations of α and θ (the cart-pendulum's states 2 and 3) held over Δ
Eigen::Matrix4d ProcessNoise(const Eigen::MatrixXd& A, double period_s, const Eigen::Vector2d& accel_std);
// the steady-state gain of the filter: from the DARE's dual (riccati.h)
Eigen::Matrix<double, 4, 2> SteadyKalmanGain(const Eigen::Matrix4d& Abar, const Eigen::Matrix4d& Qd,
                                             const Eigen::Matrix2d& R);

// what the filter did with the measurements it was given
struct KalmanCounts {
  std::int64_t fused = 0;         // every measurement fused, those out of order included
  std::int64_t out_of_order = 0;  // fused in its place before newer ones
  std::int64_t too_old = 0;       // left out: older than the history kept, or its inputs gone
  std::int64_t restarts = 0;      // the inputs to advance over were gone: restarted at the measurement
};

class KalmanVelocity {
 public:
  // the fused measurements kept for one that comes out of order, in periods before the
  // newest: a measurement later than this behind the newest has lost its use
  static constexpr std::int64_t kHistoryPeriods = 64;

  KalmanVelocity(const control::Discretization& disc, const control::ExtendedSystem& ext, const Eigen::Matrix4d& Qd,
                 const Eigen::Vector2d& position_std);
  // fuses the measurement of s_j (positions used, velocities ignored), in whatever order
  // the measurements come
  void Fuse(std::int64_t j, const Eigen::VectorXd& measured, const control::InputLog& log);
  // x̂ at the newest fused s_j; j() = -1 before the first
  const Eigen::VectorXd& estimate() const { return estimate_; }
  std::int64_t j() const { return history_.empty() ? -1 : history_.back().j; }
  const Eigen::Matrix<double, 4, 2>& last_gain() const { return K_; }
  const KalmanCounts& counts() const { return counts_; }

 private:
  struct Fused {
    std::int64_t j = 0;
    Eigen::Vector2d y;  // the measured positions
    Eigen::Vector4d x;  // x̂(s_j) after the update
    Eigen::Matrix4d P;  // and its covariance
  };
  // the state after `from`, advanced to s_j and updated with y; throws std::out_of_range
  // where the inputs are gone
  Fused Advance(const Fused& from, std::int64_t j, const Eigen::Vector2d& y, const control::InputLog& log);
  Fused Start(std::int64_t j, const Eigen::Vector2d& y) const;
  void FuseOutOfOrder(std::int64_t j, const Eigen::Vector2d& y, const control::InputLog& log);

  control::Discretization disc_;
  control::ExtendedSystem ext_;
  Eigen::Matrix4d Qd_;
  Eigen::Matrix2d R_;
  std::deque<Fused> history_;  // in j order, the newest last
  bool trimmed_ = false;       // fused ones have left the history (or a restart forgot them)
  Eigen::VectorXd estimate_;
  Eigen::Matrix<double, 4, 2> K_ = Eigen::Matrix<double, 4, 2>::Zero();
  KalmanCounts counts_;
};

}  // namespace twin::engine
