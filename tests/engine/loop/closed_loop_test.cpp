// The closed loop end to end: the paper's Section VI on the exact plant, the bench
// on the Bullet plant, determinism, failure statuses and the timing contract.
#include "engine/loop/closed_loop.h"

#include "control/controller.h"
#include "engine/loop/metrics.h"
#include "engine/outputs/run_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <streambuf>
#include <thread>
#include <vector>

#include "loop/loop_test_util.h"
#include "scene_test_util.h"

namespace twin::engine {
namespace {

using twin::testing::SourcePath;

using loop_test::kModelledCompute;
using loop_test::RunScene;

TEST(ClosedLoop, Section6UnperturbedConvergesAndRejects4mPlus1) {
  const RunResult r = RunScene("scenes/paper_section6.yaml", {});
  ASSERT_EQ(r.status, RunStatus::kOk);
  ASSERT_EQ(r.samples.size(), 51u);  // s_k = 0.8 k up to 40 s
  EXPECT_LT(r.samples.back().x_true.norm(), 1e-3);
  // every x(s_{4m+1}) that arrived is rejected, nothing else is
  for (const SampleRecord& s : r.samples) {
    const double arrival = s.t_s + s.tau_sc_s;
    if (arrival > 40.0) continue;  // still in flight at the end
    EXPECT_EQ(s.sc_rejected, s.k % 4 == 1) << "k = " << s.k;
  }
  EXPECT_EQ(r.sensor_to_controller.rejected, 12);
}

TEST(ClosedLoop, Section6PerturbedStaysInABand) {
  const RunResult r = RunScene("scenes/paper_section6.yaml", {"disturbance.w={amplitude: 0.2, frequency_rad_s: 2}"});
  ASSERT_EQ(r.status, RunStatus::kOk);
  double late_max = 0;
  for (const SampleRecord& s : r.samples)
    if (s.t_s >= 20) late_max = std::max(late_max, s.x_true.cwiseAbs().maxCoeff());
  EXPECT_GT(late_max, 1e-3);  // the disturbance is felt
  EXPECT_LT(late_max, 0.6);   // but the state stays near the origin (x(0) = [3, -5])
}

// Remark 3: with a constant τca = τ̄ca the prediction (13) is exact
TEST(ClosedLoop, PredictionIsExactWithConstantActuatorDelay) {
  const RunResult r =
      RunScene("scenes/paper_section6.yaml", {"network.controller_to_actuator.delay={model: constant, value_s: 1.56}"});
  int checked = 0;
  for (size_t k = 1; k < r.samples.size(); ++k) {
    const SampleRecord& s = r.samples[k];
    if (s.d < 1) continue;
    EXPECT_LT((s.x_gain - r.samples[k - 1].x_true).norm(), 1e-9 * (1 + r.samples[k - 1].x_true.norm())) << "k = " << k;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

// lqr_predicted: the LQR gain on x̂(s_k), predicted one step further than the
// predictor's x̂(s_{k-1}); exact with τca = τ̄ca, as (13) is
TEST(ClosedLoop, LqrPredictedActsOnTheExactStateAtTheUpdate) {
  const RunResult r = RunScene("scenes/paper_section6.yaml",
                               {"network.controller_to_actuator.delay={model: constant, value_s: 1.56}",
                                "baseline={type: lqr, Q: [1, 1], R: [1]}"},
                               "lqr_predicted");
  int checked = 0;
  for (const SampleRecord& s : r.samples) {
    if (s.used_k < 0) continue;
    EXPECT_LT((s.x_gain - s.x_true).norm(), 1e-9 * (1 + s.x_true.norm())) << "k = " << s.k;
    ++checked;
  }
  EXPECT_GT(checked, 20);
  // and it is not the plain LQR, which acts on the stale measurement itself
  const RunResult plain = RunScene("scenes/paper_section6.yaml",
                                   {"network.controller_to_actuator.delay={model: constant, value_s: 1.56}",
                                    "baseline={type: lqr, Q: [1, 1], R: [1]}"},
                                   "lqr");
  EXPECT_GT((plain.samples[10].x_gain - plain.samples[10].x_true).norm(), 1e-3);
}

// no state-size assumption in the loop: a 5-state LTI plant, ground truth, a lossy
// jittery network with reordering, every controller
TEST(ClosedLoop, LtiPlantOfAnySizeRuns) {
  testing::TempDir dir;
  const std::string scene = dir.Write("chain.yaml", R"(plant:
  type: lti
  A: [[-0.5, 1, 0, 0, 0], [0, -0.5, 1, 0, 0], [0, 0, -0.5, 1, 0], [0, 0, 0, -0.5, 1], [0, 0, 0, 0, -0.5]]
  B: [[0], [0], [0], [0], [1]]
sampling: {period_s: 0.1, N1: 3, N2: 1, tau_ca_nominal_s: 0.0}
controller: {design: reduced, poles: [0.9, 0.91, 0.92, 0.93, 0.94]}
baseline: {type: lqr, Q: [1, 1, 1, 1, 1], R: [10]}
network:
  sensor_to_controller: {delay: {model: uniform, min_s: 0, max_s: 0.25}, loss_probability: 0.2}
  controller_to_actuator: {delay: {model: uniform, min_s: 0.01, max_s: 0.09}, jitter: {model: uniform, min_s: 0, max_s: 0.005}}
simulation: {duration_s: 20, initial_state: [1, -1, 0.5, 0, 0]}
)");
  for (const control::ControllerInfo& c : control::Controllers()) {
    const Scene sc = LoadScene(scene);
    RunOptions o;
    o.controller = c.name;
    const RunResult r = RunClosedLoop(sc, o);
    EXPECT_EQ(r.status, RunStatus::kOk) << c.name;
    EXPECT_EQ(r.samples.back().x_true.size(), 5) << c.name;
    EXPECT_GT(r.sensor_to_controller.lost, 0) << c.name;
    EXPECT_LT(r.samples.back().x_true.norm(), 0.5 * r.samples.front().x_true.norm()) << c.name;
    const std::string csv = SamplesCsv(sc, r);
    EXPECT_NE(csv.find(",x5,meas_x1,"), std::string::npos) << c.name;
  }
}

TEST(ClosedLoop, BenchBalancesWithGroundTruthForPredictorAndLqr) {
  for (const std::string c : {"predictor", "lqr"}) {
    const RunResult r = RunScene("scenes/nipvss.yaml", {"sensing.source=ground_truth"}, c);
    EXPECT_EQ(r.status, RunStatus::kOk) << c << " at " << r.end_time_s;
    // the duration as written, not ticks × 1e-9 (30.000000000000004)
    EXPECT_EQ(r.end_time_s, 30.0);
    EXPECT_LT(r.metrics.max_abs_theta_rad, 0.06);
    // the bench's delays: τsc in (0.015, 0.023], τca in [0, 0.007]
    for (const SampleRecord& s : r.samples) {
      if (s.tau_sc_s >= 0) {
        EXPECT_GT(s.tau_sc_s, 0.015);
        EXPECT_LE(s.tau_sc_s, 0.023 + 1e-9);
      }
      if (s.tau_ca_s >= 0) {
        EXPECT_LE(s.tau_ca_s, 0.007 + 1e-9);
      }
    }
  }
}

TEST(ClosedLoop, SameSeedGivesByteIdenticalSamples) {
  const std::vector<std::string> gt = {"simulation.duration_s=3", "sensing.source=ground_truth",
                                       "sensing.noise_std=[0.001, 0.002, 0, 0]"};
  const Scene scene = LoadScene(SourcePath("scenes/nipvss.yaml"), gt);
  const std::string a = SamplesCsv(scene, RunClosedLoop(scene, {}));
  const std::string b = SamplesCsv(scene, RunClosedLoop(scene, {}));
  EXPECT_EQ(a, b);
  std::vector<std::string> seeded = gt;
  seeded.push_back("simulation.seed=2");
  const Scene other = LoadScene(SourcePath("scenes/nipvss.yaml"), seeded);
  EXPECT_NE(a, SamplesCsv(other, RunClosedLoop(other, {})));
}

// A run that keeps no samples hands each to the sink once, in k order, only when
// nothing can change it any more: its rows and metrics equal those of the kept
// samples, under loss, reordering, long delays, the camera and a run that hits the
// rail's end.
TEST(ClosedLoop, StreamedSamplesEqualTheKeptOnes) {
  struct Case {
    std::string scene;
    std::vector<std::string> overrides;
  };
  const std::vector<Case> cases = {
      {"scenes/faults/reordering_jitter.yaml", {"simulation.duration_s=4"}},
      {"scenes/faults/loss_20.yaml", {"simulation.duration_s=4"}},
      {"scenes/faults/tau_ca_beyond_delta.yaml", {"simulation.duration_s=4"}},
      {"scenes/paper_section6.yaml", {}},
      {"scenes/nipvss.yaml", {"simulation.duration_s=1", kModelledCompute}},
      {"scenes/nipvss.yaml",
       {"simulation.duration_s=3", "sensing.source=ground_truth", "simulation.initial_state=[0, 0.3, 0, 0]"}},
  };
  for (const Case& c : cases) {
    const Scene scene = LoadScene(SourcePath(c.scene), c.overrides);
    const RunResult kept = RunClosedLoop(scene, {});
    RunOptions o;
    o.keep_samples = false;
    std::vector<SampleRecord> seen;
    o.sample_sink = [&](const SampleRecord& s) { seen.push_back(s); };
    const RunResult streamed = RunClosedLoop(scene, o);
    EXPECT_TRUE(streamed.samples.empty()) << c.scene;
    ASSERT_EQ(streamed.sample_count, static_cast<std::int64_t>(kept.samples.size())) << c.scene;
    RunResult from_sink;
    from_sink.samples = seen;
    EXPECT_EQ(SamplesCsv(scene, from_sink), SamplesCsv(scene, kept)) << c.scene;
    EXPECT_EQ(streamed.status, kept.status) << c.scene;
    if (c.overrides.size() == 3) {
      EXPECT_EQ(kept.status, RunStatus::kRailLimit);
    }
    const RunMetrics a = streamed.metrics, b = kept.metrics;
    EXPECT_EQ(a.SCP_m, b.SCP_m) << c.scene;
    EXPECT_EQ(a.SPA_rad, b.SPA_rad) << c.scene;
    EXPECT_EQ(a.final_state_norm, b.final_state_norm) << c.scene;
    EXPECT_EQ(a.SPA_rad, ComputeMetrics(kept.samples).SPA_rad) << c.scene;
    EXPECT_EQ(streamed.measurement_errors.frames, kept.measurement_errors.frames) << c.scene;
    EXPECT_EQ(streamed.measurement_errors.theta_rad.sum2, kept.measurement_errors.theta_rad.sum2) << c.scene;
  }
}

// with a modelled compute time no wall clock enters the loop: vision runs repeat exactly
TEST(ClosedLoop, VisionWithModelledComputeTimeIsDeterministic) {
  const Scene scene = LoadScene(SourcePath("scenes/nipvss.yaml"), {"simulation.duration_s=1", kModelledCompute});
  const RunResult r = RunClosedLoop(scene, {});
  EXPECT_EQ(r.frames, 50);
  EXPECT_EQ(r.frames_without_detection, 0);
  EXPECT_EQ(SamplesCsv(scene, r), SamplesCsv(scene, RunClosedLoop(scene, {})));
}

TEST(ClosedLoop, FailuresEndTheRunWithAStatus) {
  // a pendulum kicked hard enough falls; the run reports it
  const RunResult fell =
      RunScene("scenes/nipvss.yaml", {"disturbance.impulses=[{time_s: 1.0, angular_impulse_Nms: 0.2}]"});
  EXPECT_EQ(fell.status, RunStatus::kFell);
  EXPECT_GT(fell.end_time_s, 1.0);
  EXPECT_LT(fell.end_time_s, 3.0);
  // a short rail is hit
  const RunResult rail = RunScene("scenes/nipvss.yaml", {"plant.rail_half_length_m=0.005"});
  EXPECT_EQ(rail.status, RunStatus::kRailLimit);
  // an unstable LTI loop diverges
  const RunResult div =
      RunScene("scenes/paper_section6.yaml", {"controller.gain=[[0, 0, 0, 0, 0, 0, 0, 0, 0]]",
                                              "plant.A=[[0.5, 1], [0, 0.5]]", "simulation.divergence_norm=100"});
  EXPECT_EQ(div.status, RunStatus::kDiverged);
}

TEST(ClosedLoop, LostMeasurementsAreCountedAndPredictedAcross) {
  const RunResult r =
      RunScene("scenes/nipvss.yaml", {"simulation.duration_s=10", "network.sensor_to_controller.loss_probability=0.2"});
  EXPECT_EQ(r.status, RunStatus::kOk);
  EXPECT_GT(r.sensor_to_controller.lost, 50);
  EXPECT_GT(r.updates_beyond_N1, 0);  // runs of losses push d past N1 - 1
}

// receiver: accept_all with delays of up to 10 periods: the controller acts on each
// measurement as it comes, older than the one before or not, and keeps the inputs that
// those still in flight need
TEST(ClosedLoop, AReceiverThatAcceptsAllActsOnMeasurementsOutOfOrder) {
  for (const char* seed : {"simulation.seed=1", "simulation.seed=2", "simulation.seed=3"}) {
    const RunResult r = RunScene("scenes/bench_nipvss.yaml",
                                 {"simulation.duration_s=30", "sensing.source=ground_truth", seed,
                                  "network.sensor_to_controller.receiver=accept_all",
                                  "network.sensor_to_controller.delay={model: uniform, min_s: 0, max_s: 0.2}"});
    ASSERT_EQ(r.status, RunStatus::kOk) << seed;
    std::vector<std::pair<double, std::int64_t>> arrivals;  // (ξ_j, j) of the accepted
    for (const SampleRecord& s : r.samples)
      if (!s.sc_lost && !s.sc_rejected) arrivals.emplace_back(s.t_s + s.tau_sc_s, s.k);
    std::sort(arrivals.begin(), arrivals.end());
    // u_k acts on the measurement accepted last before s_k
    std::int64_t back = 0, newest = -1;
    size_t next = 0;
    std::int64_t last = -1;
    for (const SampleRecord& s : r.samples) {
      while (next < arrivals.size() && arrivals[next].first < s.t_s) last = arrivals[next++].second;
      ASSERT_EQ(s.used_k, last) << seed << " at k = " << s.k;
      if (s.used_k >= 0 && s.used_k < newest) ++back;
      newest = std::max(newest, s.used_k);
    }
    EXPECT_GT(back, 100) << seed;
  }
}

TEST(ClosedLoop, MetricsOnAKnownSignal) {
  std::vector<SampleRecord> s(4);
  const double alpha[] = {0.0, 0.2, 0.0, 0.2}, theta[] = {0.1, -0.1, 0.1, -0.1};
  for (int i = 0; i < 4; ++i) {
    s[i].x_true = Eigen::Vector4d(alpha[i], theta[i], 0, 0);
    s[i].u = Eigen::VectorXd::Constant(1, i % 2 ? 2.0 : -2.0);
  }
  const RunMetrics m = ComputeMetrics(s);
  EXPECT_DOUBLE_EQ(m.MCP_m, 0.1);
  EXPECT_DOUBLE_EQ(m.SCP_m, 0.1);
  EXPECT_DOUBLE_EQ(m.MPA_rad, 0.0);
  EXPECT_DOUBLE_EQ(m.SPA_rad, 0.1);
  EXPECT_DOUBLE_EQ(m.max_abs_theta_rad, 0.1);
  EXPECT_DOUBLE_EQ(m.control_effort_rms, 2.0);
}

}  // namespace
}  // namespace twin::engine
