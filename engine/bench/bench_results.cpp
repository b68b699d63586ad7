// The bench's aggregates over seeds (results.json) and its report (report.md).
#include <sys/utsname.h>

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/core/version.hpp>
#include <sstream>
#include <thread>

#include "engine/bench/bench.h"
#include "engine/bench/bench_json.h"
#include "engine/plant/bullet_plant.h"

namespace twin::engine {

namespace {


const char* kMetricNames[] = {
    "MCP_m", "SCP_m", "MPA_rad", "SPA_rad", "rms_theta_rad", "max_abs_theta_rad", "rms_alpha_m", "control_effort_rms"};

std::vector<double> MetricValues(const RunMetrics& m) {
  return {m.MCP_m,         m.SCP_m,
          m.MPA_rad,       m.SPA_rad,
          m.rms_theta_rad, m.max_abs_theta_rad,
          m.rms_alpha_m,   m.control_effort_rms};
}

}  // namespace

Interval MeanInterval(const std::vector<double>& v) {
  Interval out;
  out.n = static_cast<int>(v.size());
  if (v.empty()) return out;
  double sum = 0;
  for (double x : v) sum += x;
  out.mean = sum / out.n;
  if (out.n < 2) return out;
  double ss = 0;
  for (double x : v) ss += (x - out.mean) * (x - out.mean);
  const double sd = std::sqrt(ss / (out.n - 1));
  // the two-sided 95% quantile of Student's t with n - 1 degrees of freedom
  const boost::math::students_t t_law(out.n - 1);
  const double t = boost::math::quantile(boost::math::complement(t_law, 0.025));
  out.half_width = t * sd / std::sqrt(static_cast<double>(out.n));
  return out;
}

nlohmann::json RunsToJson(const std::vector<BenchRun>& runs) { return runs; }

std::vector<BenchRun> RunsFromJson(const nlohmann::json& j) { return j.get<std::vector<BenchRun>>(); }

namespace {

// runs sorted by job, checked to be exactly this scene's jobs
std::vector<BenchRun> MatchedRuns(const BenchScene& scene, const std::vector<BenchRun>& runs_in) {
  const std::vector<BenchJob> jobs = BenchJobs(scene.bench);
  std::vector<BenchRun> runs = runs_in;
  std::sort(runs.begin(), runs.end(), [](const BenchRun& a, const BenchRun& b) { return a.job.index < b.job.index; });
  if (runs.size() != jobs.size()) {
    throw std::runtime_error("the bench has " + std::to_string(jobs.size()) + " jobs but " +
                             std::to_string(runs.size()) + " runs were given (a missing or repeated shard?)");
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].job.index != jobs[i].index || runs[i].job.seed != jobs[i].seed ||
        runs[i].job.controller != jobs[i].controller || runs[i].job.kind != jobs[i].kind ||
        runs[i].job.point != jobs[i].point) {
      throw std::runtime_error("run " + std::to_string(i) + " does not match job " + std::to_string(jobs[i].index) +
                               " of this scene (shards of another scene or seed count?)");
    }
  }
  return runs;
}

nlohmann::json MetricsJson(const std::vector<const BenchRun*>& runs, std::vector<double>* means) {
  nlohmann::json out;
  std::vector<std::vector<double>> values(std::size(kMetricNames));
  for (const BenchRun* r : runs) {
    const std::vector<double> v = MetricValues(r->metrics);
    for (size_t i = 0; i < v.size(); ++i) values[i].push_back(v[i]);
  }
  for (size_t i = 0; i < values.size(); ++i) {
    const Interval iv = MeanInterval(values[i]);
    out[kMetricNames[i]] = {{"mean", iv.mean}, {"ci95", iv.half_width}};
    if (means) means->push_back(iv.mean);
  }
  return out;
}

nlohmann::json SurvivalJson(const std::vector<const BenchRun*>& runs) {
  std::vector<double> survival;
  for (const BenchRun* r : runs) survival.push_back(r->survived() ? 1.0 : 0.0);
  const Interval s = MeanInterval(survival);
  return {{"mean", s.mean}, {"ci95", s.half_width}};
}

// the sweep of one controller: metrics and survival per point; the delay margin is
// the last scale of the delay_scale axis (alone) that every seed survives
void SweepResults(const BenchScene& scene, const std::vector<BenchRun>& runs, const std::string& c, nlohmann::json& jc,
                  std::vector<std::vector<double>>& point_means) {
  if (!scene.bench.sweep) return;
  const std::vector<std::vector<Setting>> points = SweepPoints(*scene.bench.sweep);
  nlohmann::json sweep = nlohmann::json::array();
  std::vector<std::pair<double, size_t>> delay_points;  // (scale, point) of delay_scale alone
  for (size_t p = 0; p < points.size(); ++p) {
    std::vector<const BenchRun*> mine;
    for (const BenchRun& r : runs)
      if (r.job.kind == "sweep" && r.job.controller == c && r.job.point == static_cast<int>(p)) mine.push_back(&r);
    nlohmann::ordered_json settings;
    for (const Setting& st : points[p]) settings[st.key] = st.value;
    int ok = 0;
    for (const BenchRun* r : mine) ok += r->survived();
    nlohmann::json e = {{"point", p},
                        {"settings", settings},
                        {"tau_sc_bound_s", mine.empty() ? 0.0 : mine[0]->tau_sc_bound_s},
                        {"N1", mine.empty() ? 0 : mine[0]->N1},
                        {"survival", mine.empty() ? 0.0 : static_cast<double>(ok) / mine.size()}};
    point_means.emplace_back();
    e["metrics"] = MetricsJson(mine, &point_means.back());
    // a fall's indices measure the fall: the precision of the seeds that stayed up
    std::vector<const BenchRun*> up;
    for (const BenchRun* r : mine)
      if (r->survived()) up.push_back(r);
    e["metrics_of_survivors"] = up.empty() ? nlohmann::json(nullptr) : MetricsJson(up, nullptr);
    sweep.push_back(e);
    if (points[p].size() == 1 && points[p][0].key == kDelayScaleKey)
      delay_points.emplace_back(std::stod(points[p][0].value), p);
  }
  jc["sweep"] = sweep;
  if (delay_points.empty()) return;
  std::sort(delay_points.begin(), delay_points.end());
  double margin_s = 0, margin_scale = 0;
  for (const auto& [f, p] : delay_points) {
    if (sweep[p]["survival"].get<double>() < 1.0) break;
    margin_s = sweep[p]["tau_sc_bound_s"].get<double>();
    margin_scale = f;
  }
  jc["delay_margin_s"] = margin_scale > 0 ? nlohmann::json(margin_s) : nlohmann::json(nullptr);
  jc["delay_margin_scale"] = margin_scale > 0 ? nlohmann::json(margin_scale) : nlohmann::json(nullptr);
}

// the margins of one controller over seeds: median and minimum (a censored seed
// counts as hi, a seed below lo as lo) and the survival curve: at each seed's margin,
// the fraction of seeds whose margin reaches it
nlohmann::json MarginResults(const BenchScene& scene, const std::vector<BenchRun>& runs, const std::string& c, int point) {
  std::vector<double> margins;
  int censored = 0, below = 0;
  nlohmann::json per_seed = nlohmann::json::array();
  for (const BenchRun& r : runs) {
    if (r.job.kind != "margin" || r.job.controller != c || r.job.point != point) continue;
    margins.push_back(r.margin);
    censored += r.margin_end == "censored";
    below += r.margin_end == "below_lo";
    per_seed.push_back(
        {{"seed", r.job.seed}, {"margin", r.margin}, {"end", r.margin_end}, {"trials", r.trials.size()}});
  }
  std::vector<double> sorted = margins;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  const double median = n == 0 ? 0.0 : n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  nlohmann::json survival = nlohmann::json::array();
  for (size_t i = 0; i < n; ++i)
    if (i == 0 || sorted[i] != sorted[i - 1])
      survival.push_back({{"value", sorted[i]}, {"fraction", static_cast<double>(n - i) / n}});
  return {{"key", scene.bench.margin->key},
          {"median", median},
          {"median_censored", 2 * censored > static_cast<int>(n)},
          {"min", n ? sorted.front() : 0.0},
          {"censored", censored},
          {"below_lo", below},
          {"survival", survival},
          {"per_seed", per_seed}};
}

// results.json's key of the indices normalized to the controller `base`
std::string NormalizedKey(const std::string& base) { return "normalized_to_" + base; }

// the four indices without a ratio: each null
nlohmann::json NoRatios() {
  nlohmann::json norm;
  for (size_t i = 0; i < 4; ++i) norm[kMetricNames[i]] = nullptr;
  return norm;
}

nlohmann::json Normalized(const std::vector<double>& m, const std::vector<double>& to) {
  nlohmann::json norm;
  for (size_t i = 0; i < 4; ++i) {
    const double base = std::abs(to[i]);
    norm[kMetricNames[i]] = base > 0 ? nlohmann::json(std::abs(m[i]) / base) : nlohmann::json(nullptr);
  }
  return norm;
}

}  // namespace

nlohmann::json BenchResults(const BenchScene& scene, const std::vector<BenchRun>& runs_in) {
  const std::vector<BenchRun> runs = MatchedRuns(scene, runs_in);
  nlohmann::json out;
  out["scene"] = {{"name", scene.name}, {"sha256", scene.sha256}};
  out["seeds"] = scene.bench.seeds;
  out["first_seed"] = scene.bench.first_seed;
  out["duration_s"] = scene.duration_s;
  out["order"] = scene.bench.controllers;  // the scene's order of "controllers"
  std::map<std::string, std::vector<double>> means;                     // controller → metric means
  std::map<std::string, std::vector<std::vector<double>>> point_means;  // controller → point → means
  for (const std::string& name : scene.bench.controllers) {
    std::vector<const BenchRun*> mine;
    for (const BenchRun& r : runs)
      if (r.job.kind == "nominal" && r.job.controller == name) mine.push_back(&r);
    nlohmann::json& jc = out["controllers"][name];
    jc["metrics"] = MetricsJson(mine, &means[name]);
    jc["survival"] = SurvivalJson(mine);
    SweepResults(scene, runs, name, jc, point_means[name]);
    if (const auto& m = scene.bench.margin) {
      jc["margin"] = MarginResults(scene, runs, name, -1);
      if (m->at_sweep_points)
        for (size_t p = 0; p < jc["sweep"].size(); ++p)
          jc["sweep"][p]["margin"] = MarginResults(scene, runs, name, static_cast<int>(p));
    }
  }
  // Fig. 8: the four indices relative to bench.normalize_to's (absolute values of the
  // means); none where a seed of the base fell, whose indices then measure its fall
  const std::string& base = scene.bench.normalize_to;
  if (means.count(base)) {
    const std::string key = NormalizedKey(base);
    const nlohmann::json& b = out["controllers"][base];
    const bool base_fell = b["survival"]["mean"].get<double>() < 1.0;
    for (auto& [name, m] : means) {
      out["controllers"][name][key] = base_fell ? NoRatios() : Normalized(m, means[base]);
      for (size_t p = 0; p < point_means[name].size(); ++p) {
        const bool fell = b["sweep"][p]["survival"].get<double>() < 1.0;
        out["controllers"][name]["sweep"][p][key] =
            fell ? NoRatios() : Normalized(point_means[name][p], point_means[base][p]);
      }
    }
  }
  return out;
}

namespace {

const char* const kFig8[] = {"MCP_m", "SCP_m", "MPA_rad", "SPA_rad"};

// the controllers in the scene's order (bench.controllers), each with its results
std::vector<std::pair<std::string, const nlohmann::json*>> InSceneOrder(const BenchScene& scene,
                                                                        const nlohmann::json& results) {
  std::vector<std::pair<std::string, const nlohmann::json*>> out;
  for (const std::string& name : scene.bench.controllers)
    if (results["controllers"].contains(name)) out.emplace_back(name, &results["controllers"][name]);
  return out;
}

// a number as report.md prints it: four significant digits
std::string Rounded(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

// a ratio as report.md prints it, "–" where it is null
std::string Ratio(const nlohmann::json& v) {
  return v.is_null() ? std::string("–") : std::to_string(v.get<double>()).substr(0, 6);
}

void ReportMetrics(std::ostringstream& o, const BenchScene& scene, const nlohmann::json& results) {
  o << "# twin bench: " << scene.name << "\n\nScene by content: SHA-256 " << scene.sha256 << "\n\n"
    << results["seeds"] << " seeds from " << results["first_seed"] << ", " << scene.duration_s
    << " s each; common random numbers (one seed fixes every delay, loss and noise draw for all controllers).\n\n"
    << "## Metrics (mean ± 95% CI over seeds)\n\n| controller | survival |";
  for (const char* m : kMetricNames) o << " " << m << " |";
  o << "\n|---|---|";
  for (size_t i = 0; i < std::size(kMetricNames); ++i) o << "---|";
  o << "\n";
  for (const auto& [name, cp] : InSceneOrder(scene, results)) {
    const nlohmann::json& c = *cp;
    o << "| " << name << " | " << c["survival"]["mean"].get<double>() << " |";
    for (const char* m : kMetricNames)
      o << " " << c["metrics"][m]["mean"].get<double>() << " ± " << c["metrics"][m]["ci95"].get<double>() << " |";
    o << "\n";
  }
}

// Fig. 8's indices normalized to bench.normalize_to, and where each controller does
// better than it (a ratio below 1)
void ReportNormalized(std::ostringstream& o, const BenchScene& scene, const nlohmann::json& results) {
  const std::string& base = scene.bench.normalize_to;
  if (!results["controllers"].contains(base)) return;
  const std::string key = NormalizedKey(base);
  o << "\n## Normalized to " << base << " (Fig. 8; smaller is better)\n\n| controller | MCP | SCP | MPA | SPA "
       "|\n|---|---|---|---|---|\n";
  for (const auto& [name, cp] : InSceneOrder(scene, results)) {
    const nlohmann::json& c = *cp;
    o << "| " << name << " |";
    for (const char* m : kFig8) o << " " << Ratio(c[key][m]) << " |";
    o << "\n";
  }
  o << "\n";
  for (const auto& [name, cp] : InSceneOrder(scene, results)) {
    const nlohmann::json& c = *cp;
    if (name == base) continue;
    std::string better;
    for (const char* m : kFig8)
      if (!c[key][m].is_null() && c[key][m].get<double>() < 1) better += (better.empty() ? "" : ", ") + std::string(m);
    o << "- " << name << " does better than " << base << " on: " << (better.empty() ? "nothing" : better) << "\n";
  }
}

// one row of the sweep's table: a point's settings, a controller's indices there
void ReportSweepRow(std::ostringstream& o, const std::string& name, const nlohmann::json& e, const std::string& key) {
  std::string label;
  for (const auto& [k, v] : e["settings"].items()) label += (label.empty() ? "" : ", ") + k + " = " + v.get<std::string>();
  o << "| " << label << " | " << name << " | " << e["survival"].get<double>() << " | "
    << e["metrics"]["SCP_m"]["mean"].get<double>() << " | " << e["metrics"]["SPA_rad"]["mean"].get<double>() << " |";
  for (const char* m : kFig8) o << " " << Ratio(e.contains(key) ? e[key][m] : nlohmann::json()) << " |";
  if (e.contains("margin")) {
    const auto& g = e["margin"];
    o << " " << (g["median_censored"].get<bool>() ? "≥ " : "") << g["median"].get<double>() << " ("
      << g["min"].get<double>() << ") |";
  } else {
    o << " – |";
  }
  o << "\n";
}

void ReportSweep(std::ostringstream& o, const BenchScene& scene, const nlohmann::json& results) {
  if (!scene.bench.sweep) return;
  const std::string& base = scene.bench.normalize_to;
  o << "\n## Sweep (" << (scene.bench.sweep->mode == SweepMode::kGrid ? "grid" : "one key at a time") << ", "
    << scene.bench.sweep->duration_s << " s runs; mean over seeds; normalized to " << base
    << " at the same point)\n\n| point | controller | survival | SCP_m | SPA_rad | MCP/" << base << " | SCP/" << base
    << " | MPA/" << base << " | SPA/" << base << " | margin median (min) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  const auto& controllers = results["controllers"];
  const size_t n_points = controllers.begin()->at("sweep").size();
  for (size_t p = 0; p < n_points; ++p)
    for (const auto& [name, c] : InSceneOrder(scene, results)) ReportSweepRow(o, name, (*c)["sweep"][p], NormalizedKey(base));
  if (controllers.begin()->contains("delay_margin_s")) {
    o << "\n| controller | delay margin: τsc bound every seed survives (s) | delay scale |\n|---|---|---|\n";
    for (const auto& [name, c] : InSceneOrder(scene, results)) {
      const nlohmann::json& margin_s = (*c)["delay_margin_s"];
      const nlohmann::json& f = (*c)["delay_margin_scale"];
      o << "| " << name << " | " << (margin_s.is_number() ? Rounded(margin_s.get<double>()) : std::string("–")) << " | "
        << (f.is_number() ? Rounded(f.get<double>()) : std::string("–")) << " |\n";
    }
  }
}

void ReportMargin(std::ostringstream& o, const BenchScene& scene, const nlohmann::json& results) {
  const auto& m = scene.bench.margin;
  if (!m) return;
  o << "\n## Margin of " << m->key << " (bisection in [" << m->lo << ", " << m->hi << "] to " << m->tolerance << ", "
    << m->duration_s << " s runs)\n\n| controller | median | min | censored at hi | below lo |\n|---|---|---|---|---|\n";
  for (const auto& [name, c] : InSceneOrder(scene, results)) {
    const auto& g = (*c)["margin"];
    o << "| " << name << " | " << (g["median_censored"].get<bool>() ? "≥ " : "") << g["median"].get<double>() << " | "
      << g["min"].get<double>() << " | " << g["censored"] << " | " << g["below_lo"] << " |\n";
  }
}

void ReportMachine(std::ostringstream& o, const BenchScene& scene, const std::vector<BenchRun>& runs) {
  double wall = 0;
  for (const BenchRun& r : runs) wall += r.wall_s;
  utsname u{};
  uname(&u);
  o << "\n## Machine and versions\n\n- " << std::thread::hardware_concurrency() << " hardware threads, " << u.sysname
    << " " << u.release << " " << u.machine << "\n- twin " TWIN_VERSION ", Bullet " << BulletVersion()
    << " (double), OpenCV " << CV_VERSION << ", Eigen " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "."
    << EIGEN_MINOR_VERSION << "\n- " << runs.size() << " runs, " << wall << " s of run wall time in all\n"
    << "\n## Scene (resolved)\n\n```json\n"
    << scene.resolved.dump(2) << "\n```\n";
}

}  // namespace

std::string BenchReport(const BenchScene& scene, const nlohmann::json& results, const std::vector<BenchRun>& runs) {
  std::ostringstream o;
  o.precision(4);
  ReportMetrics(o, scene, results);
  ReportNormalized(o, scene, results);
  ReportSweep(o, scene, results);
  ReportMargin(o, scene, results);
  ReportMachine(o, scene, runs);
  return o.str();
}

}  // namespace twin::engine
