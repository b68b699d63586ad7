// The closed loop with the camera in the loop: balance, the noise table a seed's runs
// share, when the estimator runs, and the measured compute time in τsc.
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

TEST(ClosedLoopVision, BenchBalancesWithTheCameraInTheLoop) {
  // the realistic camera as shipped (lens, sensor, lab wall, the committed calibration)
  for (const std::string c : {"predictor", "lqr"}) {
    SCOPED_TRACE(c);
    const RunResult r = RunScene("scenes/nipvss.yaml", {kModelledCompute}, c);
    EXPECT_EQ(r.status, RunStatus::kOk) << "ended at " << r.end_time_s;
    EXPECT_NEAR(r.end_time_s, 30.0, 1e-9);
    EXPECT_EQ(r.frames, 1500);
    EXPECT_EQ(r.frames_without_detection, 0);
    EXPECT_LT(r.metrics.max_abs_theta_rad, 0.08);
    // the estimate sent at s_k is close to the truth at s_k (exposure lasts 3 ms)
    double worst = 0;
    int measured = 0;
    for (const SampleRecord& s : r.samples) {
      if (s.x_measured.size() != 4) continue;  // the last frame is still being exposed at the end
      worst = std::max(worst, std::abs(s.x_measured(1) - s.x_true(1)));
      ++measured;
    }
    EXPECT_EQ(measured, 1500);
    EXPECT_LT(worst, 0.01);
  }
}

// A run on a thread whose last run had the same seed takes that run's noise table and
// the noise stream past it (VisionPipeline): it must measure what a first run measures.
TEST(ClosedLoopVision, ARunAfterOneOfItsSeedMeasuresWhatAFirstRunDoes) {
  auto measured = [](int seed) {
    const RunResult r = RunScene("scenes/bench_nipvss.yaml",
                                 {"simulation.duration_s=0.6", "simulation.seed=" + std::to_string(seed)}, "predictor");
    EXPECT_EQ(r.status, RunStatus::kOk);
    std::vector<double> x;
    for (const SampleRecord& s : r.samples)
      for (int i = 0; i < s.x_measured.size(); ++i) x.push_back(s.x_measured(i));
    return x;
  };
  const std::vector<double> first = measured(2);
  const std::vector<double> again = measured(2);  // the kept table
  const std::vector<double> other = measured(3);
  const std::vector<double> drawn = measured(2);  // drawn again after seed 3's
  ASSERT_EQ(first.size(), 4u * 30u);
  EXPECT_EQ(again, first);
  EXPECT_EQ(drawn, first);
  EXPECT_NE(other, first);
}

// Where the compute time does not read the estimator's clock, the estimator runs when
// its frame's packet leaves (sensing.h) while a second renderer draws the next
// exposure's first sub-frames: the results are those of estimating each frame at once,
// which the measured mode does (with scale 0 it is a constant offset, as the model is).
// With 15 ms the packet leaves before the next frame is formed; with 30 ms after it, so
// the frame is estimated then and two frames wait at a time.
TEST(ClosedLoopVision, EstimatingWhenThePacketLeavesGivesTheResultsOfEstimatingAtOnce) {
  for (const std::string compute_s : {"0.015", "0.03"}) {
    const Scene at_once = LoadScene(
        SourcePath("scenes/nipvss.yaml"),
        {"simulation.duration_s=1", "vision.compute_time={mode: measured, scale: 0, offset_s: " + compute_s + "}"});
    const Scene waiting =
        LoadScene(SourcePath("scenes/nipvss.yaml"),
                  {"simulation.duration_s=1",
                   "vision.compute_time={mode: model, delay: {model: constant, value_s: " + compute_s + "}}"});
    for (const int render_threads : {1, 2}) {
      RunOptions o;
      o.render_threads = render_threads;
      const RunResult a = RunClosedLoop(at_once, o), b = RunClosedLoop(waiting, o);
      ASSERT_EQ(a.status, RunStatus::kOk) << compute_s;
      EXPECT_EQ(b.frames, a.frames) << compute_s;
      EXPECT_EQ(b.sensor_to_controller.sent, a.sensor_to_controller.sent) << compute_s;
      EXPECT_EQ(b.sensor_to_controller.accepted, a.sensor_to_controller.accepted) << compute_s;
      EXPECT_EQ(b.sensor_to_controller.overtaking, a.sensor_to_controller.overtaking) << compute_s;
      EXPECT_EQ(SamplesCsv(waiting, b), SamplesCsv(at_once, a)) << compute_s << " s, " << render_threads;
    }
  }
}

TEST(ClosedLoopVision, MeasuredComputeTimeEntersTauSc) {
  const RunResult r =
      RunScene("scenes/nipvss.yaml", {"simulation.duration_s=2", "vision.compute_time={mode: measured, scale: 1}"});
  ASSERT_EQ(r.frames, 100);
  ASSERT_EQ(r.measured_compute_s.size(), 100u);
  const Scene scene = LoadScene(SourcePath("scenes/nipvss.yaml"));
  for (const SampleRecord& s : r.samples) {
    if (s.tau_sc_s < 0) continue;
    // τsc = camera latency + compute + transmission in [0, 7 ms]
    EXPECT_GE(s.tau_sc_s + 1e-9, scene.camera.latency_s() + s.processing_s);
    EXPECT_LE(s.tau_sc_s, scene.camera.latency_s() + s.processing_s + 0.007 + 1e-9);
    EXPECT_GT(s.processing_s, 0.0);
  }
}

}  // namespace
}  // namespace twin::engine
