// The controller's Kalman filter (engine/loop/kalman_velocity.h): its gain settles to
// the steady gain of the DARE's dual, whose cart part is the α-β filter's of Kalata
// (1984) for a double integrator with accelerations held over each period; measurements
// out of order give the estimate of their time order; and on the bench its velocities
// are nearer the truth than the backward difference's.
#include "engine/loop/kalman_velocity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "control/design.h"
#include "control/discretize.h"
#include "engine/loop/closed_loop.h"
#include "loop/loop_test_util.h"

namespace twin::engine {
namespace {

using loop_test::RunScene;

struct Bench {
  control::PlantModel p = control::CartPendulumModel(29.427, 2.9997);
  control::Discretization disc = control::Discretize(p.A, p.B, 0.02, 0.0, 1);
  control::ExtendedSystem ext = control::BuildExtendedSystem(disc, 2, 1, true);
};

TEST(Kalman, TheGainSettlesToTheSteadyGainWhoseCartPartIsTheAlphaBetaFilters) {
  const Bench b;
  const double T = 0.02, sv = 2e-4, sa = 0.1;
  const Eigen::Vector2d position_std(sv, 3e-4), accel_std(sa, 1.4);
  const Eigen::Matrix4d Qd = ProcessNoise(b.p.A, T, accel_std);
  const Eigen::Matrix2d R = position_std.cwiseAbs2().asDiagonal();
  const Eigen::Matrix<double, 4, 2> K = SteadyKalmanGain(b.disc.Abar, Qd, R);
  // the cart (α, α') is decoupled from the rod: the α-β filter with tracking index
  // λ = σ_a T² / σ_v has α = −(λ² + 8λ − (λ + 4)√(λ² + 8λ)) / 8 and
  // β = (λ² + 4λ − λ√(λ² + 8λ)) / 4, the gain [α; β / T]
  const double l = sa * T * T / sv, r = std::sqrt(l * l + 8 * l);
  const double alpha = -(l * l + 8 * l - (l + 4) * r) / 8, beta = (l * l + 4 * l - l * r) / 4;
  EXPECT_NEAR(K(0, 0), alpha, 1e-9);
  EXPECT_NEAR(K(2, 0), beta / T, 1e-7);
  EXPECT_NEAR(K(1, 0), 0.0, 1e-12);
  EXPECT_NEAR(K(0, 1), 0.0, 1e-12);
  // the filter run on a measurement every period reaches that gain
  KalmanVelocity f(b.disc, b.ext, Qd, position_std);
  control::InputLog log(1);
  for (std::int64_t j = 0; j < 3000; ++j) {
    log.Push(Eigen::VectorXd::Zero(1));
    log.Push(Eigen::VectorXd::Zero(1));  // inputs run ahead of the measurements
    f.Fuse(j, Eigen::Vector4d(0.01, -0.002, 0, 0), log);
  }
  EXPECT_LT((f.last_gain() - K).norm(), 1e-9 * K.norm()) << f.last_gain() << "\n" << K;
}

// A measurement that comes out of order is fused in its place in time: whatever the
// arrival order within the history, the estimate is the in-order filter's.
TEST(Kalman, MeasurementsOutOfOrderGiveTheEstimateOfTheirTimeOrder) {
  const Bench b;
  const Eigen::Matrix4d Qd = ProcessNoise(b.p.A, 0.02, Eigen::Vector2d(0.1, 1.4));
  const Eigen::Vector2d position_std(2e-4, 3e-4);
  control::InputLog log(1);
  std::vector<Eigen::Vector4d> y;
  for (int j = 0; j < 200; ++j) {
    log.Push(Eigen::VectorXd::Constant(1, 0.3 * std::sin(0.05 * j)));
    y.emplace_back(0.01 * std::cos(0.03 * j), 0.002 * std::sin(0.07 * j), 0, 0);
  }
  // in time order, every third measurement lost
  KalmanVelocity in_order(b.disc, b.ext, Qd, position_std);
  for (int j = 0; j < 150; ++j)
    if (j % 3 != 2) in_order.Fuse(j, y[static_cast<size_t>(j)], log);
  // the same ones, each pair of neighbours swapped and every fifth one 4 places late
  std::vector<int> order;
  for (int j = 0; j < 150; ++j)
    if (j % 3 != 2) order.push_back(j);
  for (size_t i = 0; i + 1 < order.size(); i += 2) std::swap(order[i], order[i + 1]);
  for (size_t i = 0; i + 4 < order.size(); i += 5)
    std::rotate(order.begin() + i, order.begin() + i + 1, order.begin() + i + 5);
  KalmanVelocity shuffled(b.disc, b.ext, Qd, position_std);
  for (const int j : order) shuffled.Fuse(j, y[static_cast<size_t>(j)], log);
  ASSERT_EQ(shuffled.j(), in_order.j());
  EXPECT_LT((shuffled.estimate() - in_order.estimate()).norm(), 1e-12 * in_order.estimate().norm())
      << shuffled.estimate().transpose() << "\n"
      << in_order.estimate().transpose();
  EXPECT_GT(shuffled.counts().out_of_order, 40);
  EXPECT_EQ(shuffled.counts().fused, static_cast<std::int64_t>(order.size()));
  EXPECT_EQ(shuffled.counts().too_old, 0);
  // one fused already changes nothing; one older than the history is left out
  const Eigen::Vector4d before = shuffled.estimate();
  shuffled.Fuse(order[order.size() - 3], y[static_cast<size_t>(order[order.size() - 3])], log);
  EXPECT_EQ(shuffled.estimate(), before);
  shuffled.Fuse(in_order.j() - KalmanVelocity::kHistoryPeriods - 2, y[0], log);
  EXPECT_EQ(shuffled.counts().too_old, 1);
  EXPECT_EQ(shuffled.estimate(), before);
}

// With a receiver that accepts all (accept_all) and delays of several periods the filter
// fuses every accepted measurement, out of order exactly those that arrive after a newer one
TEST(Kalman, InTheLoopItFusesTheMeasurementsThatComeAfterNewerOnes) {
  const RunResult r = RunScene("scenes/bench_nipvss.yaml",
                               {"simulation.duration_s=10", "sensing.source=ground_truth", "sensing.velocity=kalman",
                                "network.sensor_to_controller.receiver=accept_all",
                                "network.sensor_to_controller.delay={model: uniform, min_s: 0, max_s: 0.1}"});
  ASSERT_EQ(r.status, RunStatus::kOk);
  ASSERT_TRUE(r.kalman);
  std::vector<std::pair<double, std::int64_t>> arrivals;  // (ξ_j, j) of the accepted
  for (const SampleRecord& s : r.samples)
    if (!s.sc_lost && !s.sc_rejected && s.tau_sc_s >= 0) arrivals.emplace_back(s.t_s + s.tau_sc_s, s.k);
  std::sort(arrivals.begin(), arrivals.end());
  const double last_update_s = r.samples.back().t_s;
  std::int64_t newest = -1, late = 0, fused = 0;
  for (const auto& [at_s, j] : arrivals) {
    // fused at the first update after its arrival (and after s_j)
    if (at_s >= last_update_s || j >= static_cast<std::int64_t>(r.samples.size()) - 1) continue;
    ++fused;
    if (j < newest) ++late;
    newest = std::max(newest, j);
  }
  EXPECT_GT(late, 50);
  EXPECT_EQ(r.kalman->out_of_order + r.kalman->too_old, late);
  EXPECT_EQ(r.kalman->too_old, 0);
  EXPECT_EQ(r.kalman->fused, fused);
  EXPECT_EQ(r.kalman->restarts, 0);
}

// RMS of the velocities the controller used against the true ones at their s_j
Eigen::Vector2d VelocityError(const RunResult& r) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (const SampleRecord& s : r.samples) {
    if (s.used_k < 0) continue;
    const SampleRecord& j = r.samples[static_cast<size_t>(s.used_k)];
    sum += (s.x_used.segment<2>(2) - j.x_true.segment<2>(2)).cwiseAbs2();
    ++n;
  }
  return (sum / n).cwiseSqrt();
}

TEST(Kalman, OnTheBenchItsVelocitiesAreNearerTheTruthThanTheDifferences) {
  const std::vector<std::string> base = {"simulation.duration_s=10"};
  auto with = [&](const std::string& v) {
    std::vector<std::string> o = base;
    o.push_back("sensing.velocity=" + v);
    return RunScene("scenes/bench_nipvss.yaml", o);
  };
  const RunResult kalman = with("kalman"), difference = with("difference");
  ASSERT_EQ(kalman.status, RunStatus::kOk);
  const Eigen::Vector2d ek = VelocityError(kalman), ed = VelocityError(difference);
  EXPECT_LT(ek(0), 0.5 * ed(0)) << ek.transpose() << " against " << ed.transpose();
  EXPECT_LT(ek(1), ed(1)) << ek.transpose() << " against " << ed.transpose();
}

}  // namespace
}  // namespace twin::engine
