// The benchmark: statistics on known values, delay margins, and shards that merge
// into exactly the unsharded result.
#include "engine/bench/bench.h"
#include "engine/bench/bench_results.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "scene_test_util.h"

namespace twin::engine {
namespace {

using twin::testing::RunCommand;
using twin::testing::SourcePath;

const std::string kTwin = TWIN_BINARY;

TEST(Bench, MeanIntervalOnKnownValues) {
  const Interval i = MeanInterval({1, 2, 3, 4, 5});
  EXPECT_DOUBLE_EQ(i.mean, 3.0);
  // s = √2.5, t(0.975, 4) = 2.7764451051977987 (tables give 2.776)
  EXPECT_NEAR(i.half_width, 2.7764451051977987 * std::sqrt(2.5) / std::sqrt(5.0), 1e-12);
  EXPECT_EQ(MeanInterval({7}).half_width, 0.0);
  // 41 values: t(0.975, 40) = 2.0210753903062737, not the normal 1.96
  std::vector<double> v(41);
  for (size_t k = 0; k < v.size(); ++k) v[k] = k % 2 ? 1.0 : -1.0;
  double ss = 0, mean = -1.0 / 41;  // 21 of -1, 20 of +1
  for (double x : v) ss += (x - mean) * (x - mean);
  EXPECT_NEAR(MeanInterval(v).half_width, 2.0210753903062737 * std::sqrt(ss / 40) / std::sqrt(41.0), 1e-12);
}

// Domain randomization: a pure function of the seed, the same for every controller,
// inside its ranges; a zero range changes nothing
TEST(Bench, RandomizedCamerasArePerSeedAndWithinTheirRanges) {
  const Scene scene = LoadScene(
      SourcePath("scenes/bench_nipvss.yaml"),
      {"bench.seeds=40", "bench.controllers=[predictor, lqr]",
       "bench.randomize_camera={irradiance_rel: 0.2, flicker_phase: true, position_mm: 3, focal_length_pct: 1, "
       "wall_reflectance: [0.6, 0.9], wall_texture_shift: true}",
       "light.flicker={mains_hz: 50, depth: 0.3}"});
  std::map<std::uint64_t, Scene> by_seed;
  std::set<double> irradiances;
  for (const BenchJob& j : BenchJobs(scene.bench)) {
    const Scene s = SceneForJob(scene, j, nullptr, nullptr);
    const auto [it, first] = by_seed.emplace(j.seed, s);
    if (!first) {  // the other controller of this seed: the same camera
      EXPECT_EQ(s.camera.position_m, it->second.camera.position_m);
      EXPECT_EQ(s.light.irradiance_w_m2, it->second.light.irradiance_w_m2);
      EXPECT_EQ(s.vision.geometry.wall.texture->offset_m, it->second.vision.geometry.wall.texture->offset_m);
      continue;
    }
    irradiances.insert(s.light.irradiance_w_m2);
    EXPECT_LE(std::abs(s.light.irradiance_w_m2 / scene.light.irradiance_w_m2 - 1), 0.2);
    EXPECT_GE(s.light.flicker->phase_rad, 0.0);
    EXPECT_LT(s.light.flicker->phase_rad, 2 * M_PI);
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(s.camera.position_m[i] - scene.camera.position_m[i]), 3e-3 + 1e-12);
    EXPECT_LE(std::abs(s.camera.focal_length_mm / scene.camera.focal_length_mm - 1), 0.01 + 1e-12);
    EXPECT_GE(s.vision.geometry.wall.reflectance, 0.6);
    EXPECT_LE(s.vision.geometry.wall.reflectance, 0.9);
    EXPECT_GE(s.vision.geometry.wall.texture->offset_m, 0.0);
    EXPECT_LT(s.vision.geometry.wall.texture->offset_m, s.vision.geometry.wall.texture->width_m);
  }
  EXPECT_EQ(by_seed.size(), 40u);
  EXPECT_EQ(irradiances.size(), 40u);  // every seed its own draw
  // the same seed again: the same draws
  Scene again = scene;
  RandomizeCamera(again, *scene.bench.randomize_camera, 7);
  EXPECT_EQ(again.camera.position_m, by_seed.at(7).camera.position_m);
  EXPECT_EQ(again.camera.focal_length_mm, by_seed.at(7).camera.focal_length_mm);
  // zero ranges leave the scene's camera as it is
  Scene still = scene;
  RandomizeCamera(still, CameraRandomization{}, 7);
  EXPECT_EQ(still.camera.position_m, scene.camera.position_m);
  EXPECT_EQ(still.light.irradiance_w_m2, scene.light.irradiance_w_m2);
  EXPECT_EQ(still.light.flicker->phase_rad, scene.light.flicker->phase_rad);
}

// bench.normalize_to: the baseline by default, any listed controller when set, and
// no other
TEST(Bench, IndicesNormalizeToTheControllerTheSceneNames) {
  const std::string file = SourcePath("scenes/bench_nipvss_fast.yaml");
  EXPECT_EQ(LoadScene(file, {"bench.controllers=[predictor, lqr]"}).bench.normalize_to, "lqr");
  EXPECT_EQ(LoadScene(file, {"bench.controllers=[predictor, nonpredictive]"}).bench.normalize_to, "");
  Scene scene =
      LoadScene(file, {"bench.seeds=2", "bench.controllers=[predictor, lqr]", "bench.normalize_to=predictor"});
  EXPECT_THROW(LoadScene(file, {"bench.controllers=[predictor, lqr]", "bench.normalize_to=nonpredictive"}),
               SceneError);
  std::vector<BenchRun> runs;
  for (const BenchJob& j : BenchJobs(scene.bench)) {
    BenchRun r;
    r.job = j;
    r.status = "ok";
    r.metrics.SCP_m = j.controller == "predictor" ? 0.05 : 0.1;
    r.metrics.SPA_rad = j.controller == "predictor" ? 0.02 : 0.01;
    runs.push_back(r);
  }
  const BenchResults typed = AggregateBench(DescribeBenchScene(scene), runs);
  const nlohmann::json res = BenchResultsToJson(typed);
  const auto& l = res["controllers"]["lqr"];
  EXPECT_FALSE(l.contains("normalized_to_lqr"));
  EXPECT_DOUBLE_EQ(l["normalized_to_predictor"]["SCP_m"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(l["normalized_to_predictor"]["SPA_rad"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(res["controllers"]["predictor"]["normalized_to_predictor"]["SCP_m"].get<double>(), 1.0);
  const std::string report = BenchReport(DescribeBenchScene(scene), typed, runs);
  EXPECT_NE(report.find("Normalized to predictor"), std::string::npos) << report;
  EXPECT_NE(report.find("- lqr does better than predictor on: SPA_rad"), std::string::npos) << report;
}

// a scene's sweep and margin switched off from the command line: null for the section,
// or the command's flags, which shards carry to their merge
TEST(Bench, TheSweepAndTheMarginCanBeSwitchedOff) {
  const std::string file = SourcePath("scenes/bench_nipvss_fast.yaml");
  const Scene shipped = LoadScene(file);
  ASSERT_TRUE(shipped.bench.sweep.has_value());
  const std::string margin = "bench.margin={key: delay_scale, lo: 1, hi: 4, tolerance: 0.5}";
  ASSERT_TRUE(LoadScene(file, {margin}).bench.margin.has_value());
  const Scene off = LoadScene(file, {margin, "bench.sweep=null", "bench.margin=~"});
  EXPECT_FALSE(off.bench.sweep.has_value());
  EXPECT_FALSE(off.bench.margin.has_value());
  for (const BenchJob& j : BenchJobs(off.bench)) EXPECT_EQ(j.kind, "nominal");
  twin::testing::TempDir dir;
  const std::string out = (dir.path() / "nominal").string();
  const auto r = RunCommand(kTwin + " bench " + file + " --seeds 1 --no-plots --no-sweep --no-margin " +
                            "--set simulation.duration_s=1 --set 'bench.controllers=[predictor, lqr]' --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json res = nlohmann::json::parse(twin::testing::ReadFile(out + "/results.json"));
  EXPECT_FALSE(res["controllers"]["lqr"].contains("sweep") && !res["controllers"]["lqr"]["sweep"].empty());
  const nlohmann::json meta = nlohmann::json::parse(twin::testing::ReadFile(out + "/bench_meta.json"));
  EXPECT_NE(meta.dump().find("bench.sweep=null"), std::string::npos) << meta.dump();
}

TEST(Bench, ResultsNormalizeToLqrAndFindTheDelayMargin) {
  Scene scene = LoadScene(SourcePath("scenes/bench_nipvss_fast.yaml"),
                          {"bench.seeds=2", "bench.controllers=[predictor, lqr]",
                           "bench.sweep={axes: [{key: delay_scale, values: [1, 2, 3]}]}"});
  std::vector<BenchRun> runs;
  for (const BenchJob& j : BenchJobs(scene.bench)) {
    BenchRun r;
    r.job = j;
    r.tau_sc_bound_s = 0.023 * j.scale();
    const bool predictor = j.controller == "predictor";
    // the predictor survives everything; LQR fails at scale 2 on one seed
    r.status = (!predictor && j.kind == "sweep" && j.scale() >= 2 && (j.scale() == 3 || j.seed == 1)) ? "fell" : "ok";
    r.metrics.SCP_m = predictor ? 0.05 : 0.1;
    r.metrics.SPA_rad = predictor ? 0.02 : 0.01;
    r.metrics.MCP_m = j.seed == 1 ? -0.01 : 0.03;  // mean 0.01 for both
    r.metrics.MPA_rad = 0.001;
    runs.push_back(r);
  }
  const BenchResults typed = AggregateBench(DescribeBenchScene(scene), runs);
  const nlohmann::json res = BenchResultsToJson(typed);
  const auto& p = res["controllers"]["predictor"];
  const auto& l = res["controllers"]["lqr"];
  EXPECT_DOUBLE_EQ(p["normalized_to_lqr"]["SCP_m"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(p["normalized_to_lqr"]["SPA_rad"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(p["normalized_to_lqr"]["MCP_m"].get<double>(), 1.0);
  EXPECT_NEAR(p["metrics"]["MCP_m"]["mean"].get<double>(), 0.01, 1e-15);
  EXPECT_NEAR(p["delay_margin_s"].get<double>(), 0.069, 1e-12);
  EXPECT_NEAR(l["delay_margin_s"].get<double>(), 0.023, 1e-12);
  EXPECT_DOUBLE_EQ(l["sweep"][1]["survival"].get<double>(), 0.5);
  // where a seed of LQR fell its indices measure the fall: no ratios to them
  EXPECT_DOUBLE_EQ(p["sweep"][0]["normalized_to_lqr"]["SCP_m"].get<double>(), 0.5);
  EXPECT_TRUE(p["sweep"][1]["normalized_to_lqr"]["SCP_m"].is_null());
  EXPECT_TRUE(l["sweep"][2]["normalized_to_lqr"]["SPA_rad"].is_null());
  runs.pop_back();
  EXPECT_THROW(AggregateBench(DescribeBenchScene(scene), runs), std::runtime_error);
}

TEST(Bench, SweepRedesignsThePredictorForTheLongerDelay) {
  const Scene scene = LoadScene(SourcePath("scenes/bench_nipvss_fast.yaml"));
  BenchJob j;
  j.kind = "sweep";
  j.settings = {{"delay_scale", "3"}};
  double bound = 0;
  int N1 = 0;
  const Scene s = SceneForJob(scene, j, &bound, &N1);
  EXPECT_NEAR(bound, 3 * 0.023, 1e-9);  // (0.007 transmission + 0.016 processing) × 3
  EXPECT_EQ(N1, 4);                     // ⌈0.069 / 0.02⌉
  EXPECT_EQ(s.design.controller.poles.size(), 10u);
  EXPECT_NO_THROW(control::DesignController(s.design));
  EXPECT_DOUBLE_EQ(s.simulation.duration_s, scene.bench.sweep->duration_s);
  // the weights of DLQR and H∞ on z_k grow with it, zero on the inputs added
  for (const char* design : {"dlqr", "hinf"}) {
    const Scene w = LoadScene(SourcePath("scenes/bench_nipvss_fast.yaml"),
                              {std::string("controller={design: ") + design + ", Q: [1, 10, 0, 0, 0, 0, 0, 0], R: [1]}"});
    const Scene ws = SceneForJob(w, j, nullptr, nullptr);
    ASSERT_EQ(ws.design.controller.Q.rows(), 10) << design;
    EXPECT_EQ(ws.design.controller.Q.topLeftCorner(8, 8), w.design.controller.Q) << design;
    EXPECT_EQ(ws.design.controller.Q.bottomRows(2).norm() + ws.design.controller.Q.rightCols(2).norm(), 0) << design;
    EXPECT_NO_THROW(control::DesignController(ws.design)) << design;
  }
}

// A margin search on the linear plant of Section VI, along the amplitude of w(t): the
// bisection lands within its tolerance of the largest value a fine grid finds to survive.
TEST(Bench, BisectionMarginEqualsAFineGridSearch) {
  const Scene scene = LoadScene(
      SourcePath("scenes/paper_section6.yaml"),
      {"disturbance.w={amplitude: [1], frequency_rad_s: 2}", "simulation.divergence_norm=12", "bench.seeds=2",
       "bench.controllers=[predictor]", "bench.margin={key: disturbance.w.amplitude, lo: 0, hi: 40, tolerance: 0.05}"});
  const std::vector<BenchRun> runs = RunBench(scene, Shard{}, 2, nullptr, nullptr);
  int searched = 0;
  for (const BenchRun& r : runs) {
    if (r.job.kind != "margin") continue;
    ++searched;
    ASSERT_EQ(r.margin_end, "found");
    // lo survives, hi fails, then the bracket halves until it is within the tolerance
    EXPECT_EQ(r.trials.size(), 2u + static_cast<size_t>(std::ceil(std::log2(40 / 0.05))));
    // the grid: the last amplitude before the first failure, in steps of 0.01
    double grid = -1;
    for (int i = 0; i <= 4000; ++i) {
      BenchJob j = r.job;
      j.settings = {{"disturbance.w.amplitude", std::to_string(0.01 * i)}};
      const Scene s = SceneForJob(scene, j, nullptr, nullptr);
      RunOptions o;
      o.controller = j.controller;
      if (RunClosedLoop(s, o).status != RunStatus::kOk) break;
      grid = 0.01 * i;
    }
    ASSERT_GT(grid, 0.5);
    EXPECT_LE(std::abs(r.margin - grid), 0.05 + 0.01) << "bisection " << r.margin << ", grid " << grid;
    EXPECT_LE(r.margin, grid + 0.01);  // the bisection's answer survives
  }
  EXPECT_EQ(searched, 2);
  const BenchResults typed = AggregateBench(DescribeBenchScene(scene), runs);
  const nlohmann::json res = BenchResultsToJson(typed);
  const auto& m = res["controllers"]["predictor"]["margin"];
  EXPECT_EQ(m["censored"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(m["min"].get<double>(), std::min(runs[2].margin, runs[3].margin));
  // a search whose hi survives is censored, one whose lo fails is below lo
  BenchRun censored, below;
  MarginConfig c;
  c.lo = 1;
  c.hi = 2;
  SearchMargin(
      c, [](double) { return true; }, censored);
  SearchMargin(
      c, [](double) { return false; }, below);
  EXPECT_EQ(censored.margin_end, "censored");
  EXPECT_EQ(censored.margin, 2.0);
  EXPECT_EQ(below.margin_end, "below_lo");
  EXPECT_EQ(below.trials.size(), 1u);
}

TEST(Bench, SweepPointsOfAGridAndOfOneKeyAtATime) {
  SweepConfig s;
  s.axes.resize(2);
  s.axes[0].key = "a";
  s.axes[0].values = {"1", "2"};
  s.axes[1].key = "b";
  s.axes[1].from = 0.001;
  s.axes[1].to = 0.1;
  s.axes[1].steps = 3;
  s.axes[1].spacing = Spacing::kLog;
  EXPECT_EQ(s.axes[1].Values(), (std::vector<std::string>{"0.001", "0.01", "0.1"}));
  const auto one = SweepPoints(s);
  ASSERT_EQ(one.size(), 5u);
  EXPECT_EQ(one[2].size(), 1u);
  EXPECT_EQ(one[2][0].key, "b");
  s.mode = SweepMode::kGrid;
  const auto grid = SweepPoints(s);
  ASSERT_EQ(grid.size(), 6u);  // the first axis slowest
  EXPECT_EQ(grid[1][0].value, "1");
  EXPECT_EQ(grid[1][1].value, "0.01");
  EXPECT_EQ(grid[3][0].value, "2");
}

// a value that does not load is reported at the axis, naming the key and the value
TEST(Bench, ASweptValueMustLoad) {
  const std::string scene = SourcePath("scenes/bench_nipvss_fast.yaml");
  try {
    LoadScene(scene, {"bench.sweep={axes: [{key: actuator.lag_s, values: [0, -1]}]}"});
    FAIL() << "a negative lag loaded";
  } catch (const SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bench.sweep.axes"), std::string::npos) << what;
    EXPECT_NE(what.find("actuator.lag_s=-1"), std::string::npos) << what;
  }
  EXPECT_THROW(LoadScene(scene, {"bench.sweep={axes: [{key: actuator.no_such_key, values: [1]}]}"}), SceneError);
  EXPECT_THROW(LoadScene(scene, {"bench.sweep={axes: [{key: delay_scale, values: [0]}]}"}), SceneError);
  EXPECT_THROW(LoadScene(scene, {"bench.sweep={axes: [{key: delay_scale, values: [1], from: 1, to: 2, steps: 2}]}"}),
               SceneError);
  EXPECT_THROW(LoadScene(scene, {"bench.margin={key: sensing.source, lo: 0, hi: 1, tolerance: 0.1}"}), SceneError);
}

// worker processes (--jobs 2, each with its own renderer) and one worker in the
// command's own process (--jobs 1): the same results, byte for byte
TEST(Bench, WorkerProcessesGiveTheOneWorkersResults) {
  twin::testing::TempDir dir;
  const std::string common = " bench " + SourcePath("scenes/bench_nipvss.yaml") +
                             " --seeds 2 --no-plots --set simulation.duration_s=1 --set 'bench.controllers=[predictor, "
                             "lqr]' --set 'bench.sweep={axes: [{key: delay_scale, values: [1, 4]}], duration_s: 1}'";
  std::string results[2];
  for (const int jobs : {1, 2}) {
    const std::string out = (dir.path() / ("jobs" + std::to_string(jobs))).string();
    const auto r = RunCommand(kTwin + common + " --jobs " + std::to_string(jobs) + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // the jobs ran where the command says: two forked workers, not threads of one
    EXPECT_NE(r.output.find(jobs == 1 ? "(1 worker thread)" : "(2 worker processes)"), std::string::npos) << r.output;
    results[jobs - 1] = twin::testing::ReadFile(out + "/results.json");
  }
  EXPECT_GT(results[0].size(), 500u);
  EXPECT_EQ(results[0], results[1]);
}

// SIGTERM to the command alone: it stops its worker processes, waits for them, exits
// 143 and leaves no output behind
TEST(Bench, SigtermStopsTheWorkersAndLeavesNothing) {
  twin::testing::TempDir dir;
  const std::string out = (dir.path() / "stopped").string();
  const auto r = RunCommand("(" + kTwin + " bench " + SourcePath("scenes/bench_nipvss.yaml") + " --jobs 2 --out " +
                            out + " & p=$!; sleep 2; kill -TERM $p; wait $p; echo exit=$?)");
  EXPECT_NE(r.output.find("exit=143"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out + "/results.json"));
  EXPECT_FALSE(std::filesystem::exists(out + "/runs.json"));
}

// a worker process that dies (here SIGKILL, as the OOM killer sends): an error naming
// the signal, exit 1, no results
TEST(Bench, AWorkerKilledIsAnErrorNotASmallerResult) {
  twin::testing::TempDir dir;
  const std::string out = (dir.path() / "killed").string();
  const auto r =
      RunCommand("(" + kTwin + " bench " + SourcePath("scenes/bench_nipvss.yaml") + " --jobs 2 --out " + out +
                 " & p=$!; sleep 2; kill -KILL $(cat /proc/$p/task/$p/children); wait $p; echo exit=$?) 2>&1");
  EXPECT_NE(r.output.find("exit=1\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ended by signal 9"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out + "/results.json"));
}

// a two-key grid and a margin search, sharded and merged: byte for byte the unsharded run
TEST(Bench, MergedShardsEqualTheUnshardedRun) {
  twin::testing::TempDir dir;
  const std::string scene = SourcePath("scenes/bench_nipvss_fast.yaml");
  const std::string common =
      " --seeds 3 --set simulation.duration_s=3 --set 'bench.controllers=[predictor, lqr]'"
      " --set 'bench.sweep={mode: grid, axes: [{key: delay_scale, values: [1, 4]}, {key: actuator.lag_s, values: [0, "
      "0.02]}], duration_s: 2}' --set 'bench.margin={key: delay_scale, lo: 1, hi: 12, tolerance: 0.5, duration_s: 2}'"
      " --jobs 2";
  const std::string whole = (dir.path() / "whole").string();
  ASSERT_EQ(RunCommand(kTwin + " bench " + scene + common + " --out " + whole).exit_code, 0);
  std::string shards;
  for (int i = 0; i < 3; ++i) {
    const std::string out = (dir.path() / ("shard" + std::to_string(i))).string();
    const auto r =
        RunCommand(kTwin + " bench " + scene + common + " --no-plots --shard " + std::to_string(i) + "/3 --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out + "/results.json"));
    shards += " " + out;
  }
  const std::string merged = (dir.path() / "merged").string();
  const auto m = RunCommand(kTwin + " merge" + shards + " --out " + merged);
  ASSERT_EQ(m.exit_code, 0) << m.output;
  const std::string a = twin::testing::ReadFile(whole + "/results.json");
  EXPECT_GT(a.size(), 500u);
  EXPECT_EQ(a, twin::testing::ReadFile(merged + "/results.json"));
  EXPECT_NE(a.find("\"actuator.lag_s\": \"0.02\""), std::string::npos);
  EXPECT_NE(a.find("\"margin\""), std::string::npos);
  for (const char* png : {"fig7_timeseries.png", "fig8_normalized.png", "grid_heatmap.png", "margin_survival.png"}) {
    EXPECT_TRUE(std::filesystem::exists(whole + "/" + png)) << png;
    EXPECT_TRUE(std::filesystem::exists(merged + "/" + png)) << png;
  }
  EXPECT_EQ(twin::testing::ReadFile(whole + "/timeseries/predictor.csv"),
            twin::testing::ReadFile(merged + "/timeseries/predictor.csv"));
  // a missing shard is an error, not a silently smaller result
  const auto missing =
      RunCommand(kTwin + " merge " + (dir.path() / "shard0").string() + " --out " + (dir.path() / "bad").string());
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("the shards are incomplete: 1/3, 2/3 missing (1 of 3 given)"), std::string::npos)
      << missing.output;
}

}  // namespace
}  // namespace twin::engine
