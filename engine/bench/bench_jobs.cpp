// The bench's jobs: their enumeration over controllers, seeds, sweep points and
// margins, the scene each runs, and one job's run (bench.h).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "engine/bench/bench.h"
#include "engine/core/interrupt.h"
#include "engine/loop/compute_time.h"
#include "engine/outputs/run_files.h"
#include "engine/plant/bullet_plant.h"
#include "network/channel.h"

namespace twin::engine {

double BenchJob::scale() const {
  for (const Setting& s : settings)
    if (s.key == kDelayScaleKey) return std::stod(s.value);
  return 1.0;
}

namespace {

// the bound of τsc at scale 1: network delay plus what the sender adds
double TauScBound(const Scene& scene) {
  const network::DelayBounds net =
      network::Channel(scene.network.sensor_to_controller.channel, 1, network::SensorLinkConfig::kName).Bounds();
  // a measured compute time has no bound beyond its offset: add 2 ms
  const bool measured = scene.vision_sensing() && std::holds_alternative<MeasuredCompute>(scene.vision.compute_time);
  const double extra = scene.sender_bound_s() + (measured ? 0.002 : 0.0);
  return net.max_s / scene.network.sensor_to_controller.channel.scale + extra;
}

}  // namespace

std::vector<std::vector<Setting>> SweepPoints(const SweepConfig& sweep) {
  std::vector<std::vector<Setting>> points;
  if (sweep.mode == SweepMode::kOneAtATime) {
    for (const SweepAxis& a : sweep.axes)
      for (const std::string& v : a.Values()) points.push_back({{a.key, v}});
    return points;
  }
  points.push_back({});
  for (const SweepAxis& a : sweep.axes) {
    std::vector<std::vector<Setting>> next;
    for (const std::vector<Setting>& p : points)
      for (const std::string& v : a.Values()) {
        next.push_back(p);
        next.back().push_back({a.key, v});
      }
    points = std::move(next);
  }
  return points;
}

std::optional<Shard> ParseShard(const std::string& text) {
  Shard s;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> s.index >> slash >> s.count) || slash != '/' || !in.eof() || s.count < 1 || s.index < 0 ||
      s.index >= s.count)
    return std::nullopt;
  return s;
}

std::vector<BenchJob> BenchJobs(const BenchConfig& b) {
  std::vector<BenchJob> jobs;
  auto add = [&](const std::string& kind, int point, const std::vector<Setting>& settings) {
    for (const std::string& c : b.controllers)
      for (int i = 0; i < b.seeds; ++i) {
        jobs.push_back({static_cast<std::int64_t>(jobs.size()), kind, point, settings, c,
                        b.first_seed + static_cast<std::uint64_t>(i)});
      }
  };
  add("nominal", -1, {});
  const std::vector<std::vector<Setting>> points =
      b.sweep ? SweepPoints(*b.sweep) : std::vector<std::vector<Setting>>{};
  for (size_t p = 0; p < points.size(); ++p) add("sweep", static_cast<int>(p), points[p]);
  if (b.margin) {
    add("margin", -1, {});
    if (b.margin->at_sweep_points)
      for (size_t p = 0; p < points.size(); ++p) add("margin", static_cast<int>(p), points[p]);
  }
  return jobs;
}

void RandomizeCamera(Scene& s, const CameraRandomization& r, std::uint64_t seed) {
  core::Rng rng(seed, "bench/randomize");
  // the draws come in a fixed order, each whether or not its range is zero
  const double irradiance = rng.Uniform(-1, 1), phase = rng.Uniform(0, 2 * M_PI);
  const double dx = rng.Uniform(-1, 1), dy = rng.Uniform(-1, 1), dz = rng.Uniform(-1, 1);
  const double focal = rng.Uniform(-1, 1), wall = rng.Uniform(0, 1), shift = rng.Uniform(0, 1);
  s.light.irradiance_w_m2 *= 1 + r.irradiance_rel * irradiance;
  if (r.flicker_phase && s.light.flicker) s.light.flicker->phase_rad = phase;
  s.camera.position_m[0] += r.position_mm * 1e-3 * dx;
  s.camera.position_m[1] += r.position_mm * 1e-3 * dy;
  s.camera.position_m[2] += r.position_mm * 1e-3 * dz;
  s.camera.focal_length_mm *= 1 + r.focal_length_pct / 100 * focal;
  rig::WallBody& w = s.vision.geometry.wall;
  if (!r.wall_reflectance.empty())
    w.reflectance = r.wall_reflectance[0] + (r.wall_reflectance[1] - r.wall_reflectance[0]) * wall;
  if (r.wall_texture_shift && w.texture) w.texture->offset_m += w.texture->width_m * shift;
}

namespace {

// τsc (and with `actuator`, τca) × f, and the predictor redesigned for the scaled bound
void ScaleDelays(Scene& s, double f, bool actuator, double* tau_sc_bound_s, int* N1) {
  const double bound = TauScBound(s) * f;
  if (f != 1.0) {
    s.network.sensor_to_controller.channel.scale *= f;
    if (actuator) s.network.controller_to_actuator.channel.scale *= f;
    control::DesignSpec& d = s.design;
    control::LengthenDelayBound(d, static_cast<int>(std::ceil(bound / d.sampling.period_s - 1e-9)));
  }
  if (tau_sc_bound_s) *tau_sc_bound_s = bound;
  if (N1) *N1 = s.design.sampling.N1;
}

// the scene with `settings` applied for seed `seed`
Scene SceneWith(const Scene& scene, const std::vector<Setting>& settings, bool scale_actuator, const BenchJob& job,
                double duration_s, double* tau_sc_bound_s, int* N1) {
  std::vector<std::string> overrides = scene.overrides;
  double f = 1.0;
  for (const Setting& st : settings) {
    if (st.key == kDelayScaleKey) {
      f = std::stod(st.value);
    } else {
      overrides.push_back(st.key + "=" + st.value);
    }
  }
  Scene s = overrides.size() == scene.overrides.size() ? scene : LoadScenePoint(scene.file, overrides);
  s.simulation.seed = job.seed;
  if (scene.bench.randomize_camera) RandomizeCamera(s, *scene.bench.randomize_camera, job.seed);
  s.simulation.controller = job.controller;
  s.simulation.duration_s = duration_s;
  ScaleDelays(s, f, scale_actuator, tau_sc_bound_s, N1);
  return s;
}

}  // namespace

Scene SceneForJob(const Scene& scene, const BenchJob& job, double* tau_sc_bound_s, int* N1) {
  double duration_s = scene.simulation.duration_s;
  bool scale_actuator = false;
  if (job.kind == "sweep") {
    duration_s = scene.bench.sweep->duration_s;
    for (const SweepAxis& a : scene.bench.sweep->axes)
      if (a.key == kDelayScaleKey) scale_actuator = a.actuator;
  }
  if (job.kind == "margin") duration_s = scene.bench.margin->duration_s;
  return SceneWith(scene, job.settings, scale_actuator, job, duration_s, tau_sc_bound_s, N1);
}

void SearchMargin(const MarginConfig& m, const std::function<bool(double)>& survives, BenchRun& out) {
  auto trial = [&](double v) {
    const bool ok = survives(v);
    out.trials.push_back({v, ok});
    return ok;
  };
  if (!trial(m.lo)) {
    out.margin = m.lo;
    out.margin_end = "below_lo";
    return;
  }
  if (trial(m.hi)) {
    out.margin = m.hi;
    out.margin_end = "censored";
    return;
  }
  double lo = m.lo, hi = m.hi;
  while (hi - lo > m.tolerance) {
    const double mid = 0.5 * (lo + hi);
    (trial(mid) ? lo : hi) = mid;
  }
  out.margin = lo;
  out.margin_end = "found";
}

// One job's run(s). `csv`, when not null, receives the nominal run's samples.csv.
BenchRun RunJob(const Scene& scene, const BenchJob& job, std::string* csv, const RunOptions::LawFactory& law) {
  BenchRun out;
  out.job = job;
  RunOptions o;
  o.controller = job.controller;
  o.law = law;
  o.stop = &core::StopFlag();
  o.keep_samples = csv != nullptr;
  if (job.kind == "margin") {
    const MarginConfig& m = *scene.bench.margin;
    SearchMargin(
        m,
        [&](double v) {
          BenchJob trial = job;
          trial.settings.push_back({m.key, OverrideNumber(v)});
          bool scale_actuator = m.key == kDelayScaleKey && m.actuator;
          if (scene.bench.sweep)
            for (const SweepAxis& a : scene.bench.sweep->axes)
              if (a.key == kDelayScaleKey && trial.point >= 0) scale_actuator = a.actuator;
          const Scene s = SceneWith(scene, trial.settings, scale_actuator, trial, m.duration_s, nullptr, nullptr);
          const RunResult r = RunClosedLoop(s, o);
          out.wall_s += r.wall_s;
          core::ThrowIfStopped();
          return r.status == RunStatus::kOk;
        },
        out);
    out.status = "ok";
    return out;
  }
  const Scene s = SceneForJob(scene, job, &out.tau_sc_bound_s, &out.N1);
  const RunResult r = RunClosedLoop(s, o);
  out.status = ToString(r.status);
  out.end_time_s = r.end_time_s;
  out.wall_s = r.wall_s;
  out.metrics = r.metrics;
  if (csv) *csv = SamplesCsv(s, r);
  return out;
}

// only the first seed's nominal runs give their samples (for the time-series plot)
bool KeepsSamples(const Scene& scene, const BenchJob& job) {
  return job.kind == "nominal" && job.seed == scene.bench.first_seed;
}

}  // namespace twin::engine
