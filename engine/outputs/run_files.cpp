#include "engine/outputs/run_files.h"

#include "engine/outputs/json_types.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace twin::engine {
namespace {

std::vector<std::string> StateNames(const Scene& scene) {
  if (scene.cart_pendulum()) return {"alpha_m", "theta_rad", "alpha_dot_mps", "theta_dot_radps"};
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i < scene.design.plant.A.rows(); ++i) names.push_back("x" + std::to_string(i + 1));
  return names;
}

// as printf's %.9g (std::to_chars' general format with a precision is specified so),
// without printf's format parsing
void Num(std::string& out, double v) {
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
  out.append(buf, r.ptr);
}

void Vec(std::string& out, const Eigen::VectorXd& v, Eigen::Index n) {
  for (Eigen::Index i = 0; i < n; ++i) {
    out += ',';
    if (v.size() == n) Num(out, v(i));
  }
}

}  // namespace

SamplesCsvWriter::SamplesCsvWriter(const Scene& scene, std::ostream& out) : out_(out) {
  const std::vector<std::string> names = StateNames(scene);
  n_ = static_cast<Eigen::Index>(names.size());
  m_ = scene.design.plant.B.cols();
  buffer_ = "k,t_s";
  for (const char* prefix : {"", "meas_", "used_", "gain_"})
    for (const auto& name : names) buffer_ += "," + std::string(prefix) + name;
  buffer_ += ",used_k";
  for (Eigen::Index i = 0; i < m_; ++i) buffer_ += m_ == 1 ? ",u" : ",u" + std::to_string(i + 1);
  buffer_ += ",d,processing_s,tau_sc_s,tau_ca_s,detected,sc_lost,sc_rejected,ca_lost,ca_rejected,beyond_N1\n";
}

void SamplesCsvWriter::Add(const SampleRecord& s) {
  std::string& out = buffer_;
  out += std::to_string(s.k);
  out += ',';
  Num(out, s.t_s);
  Vec(out, s.x_true, n_);
  Vec(out, s.x_measured, n_);
  Vec(out, s.x_used, n_);
  Vec(out, s.x_gain, n_);
  out += ',' + std::to_string(s.used_k);
  Vec(out, s.u, m_);
  out += ',' + std::to_string(s.d) + ',';
  Num(out, s.processing_s);
  out += ',';
  if (s.tau_sc_s >= 0) Num(out, s.tau_sc_s);
  out += ',';
  if (s.tau_ca_s >= 0) Num(out, s.tau_ca_s);
  for (bool f : {s.detected, s.sc_lost, s.sc_rejected, s.ca_lost, s.ca_rejected, s.beyond_N1}) out += f ? ",1" : ",0";
  out += '\n';
  if (buffer_.size() >= kFlushBytes) Flush();
}

void SamplesCsvWriter::Flush() {
  out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
}

std::string SamplesCsv(const Scene& scene, const RunResult& r) {
  std::ostringstream out;
  SamplesCsvWriter writer(scene, out);
  for (const SampleRecord& s : r.samples) writer.Add(s);
  writer.Flush();
  return out.str();
}

namespace {

// the camera's estimate of x(s_k) against the truth at the trigger s_k, over the
// frames with a detection: bias, RMS and largest error of θ and α
nlohmann::json MeasurementError(const RunResult& r) {
  const MeasurementErrors& e = r.measurement_errors;
  const std::int64_t n = e.frames;
  auto json = [n](const ErrorStat& s) -> nlohmann::json {
    if (n == 0) return nullptr;
    return {{"bias", s.sum / n}, {"rms", std::sqrt(s.sum2 / n)}, {"max", s.max_abs}};
  };
  return {{"frames", n},
          {"against", "the true state at the trigger s_k"},
          {"theta_rad", json(e.theta_rad)},
          {"alpha_m", json(e.alpha_m)}};
}

nlohmann::json VisionSummary(const Scene& scene, const RunResult& r) {
  if (!scene.vision_sensing()) return nullptr;
  const char* mode =
      std::visit([](const auto& m) { return std::decay_t<decltype(m)>::kName; }, scene.vision.compute_time);
  nlohmann::json j = {{"frames", r.frames},
                      {"frames_without_detection", r.frames_without_detection},
                      {"camera_latency_s", scene.camera.latency_s()},
                      {"compute_time_mode", mode}};
  std::vector<double> c = r.measured_compute_s;
  if (!c.empty()) {
    std::sort(c.begin(), c.end());
    auto q = [&](double f) { return c[static_cast<size_t>(f * (c.size() - 1))]; };
    j["measured_compute_s"] = {
        {"min", c.front()}, {"median", q(0.5)}, {"p90", q(0.9)}, {"p99", q(0.99)}, {"max", c.back()}};
  }
  j["measurement_error"] = MeasurementError(r);
  return j;
}

}  // namespace

constexpr const char* kProfileStages[] = {"physics", "render", "sensor", "estimator", "control",
                                          "network", "loop",   "video",  "outputs"};

nlohmann::json ProfileJson(const RunResult& r, double outputs_s, double video_finish_s) {
  const StageProfile& p = r.profile;
  nlohmann::json stages = {{"physics", p.physics_s},
                           {"render", p.render_s},
                           {"sensor", p.sensor_s},
                           {"estimator", p.estimator_s},
                           {"control", p.control_s},
                           {"network", p.network_s},
                           {"loop", p.loop_s},
                           {"video", p.video_s + video_finish_s},
                           {"outputs", p.outputs_s + outputs_s}};
  double total = 0;
  for (const auto& [name, seconds] : stages.items()) total += seconds.get<double>();
  return {{"stages_s", stages}, {"total_s", total}, {"realtime_factor", total > 0 ? r.simulated_s / total : 0.0}};
}

std::string ProfileTable(const nlohmann::json& profile) {
  std::string out = "stage            wall s    share\n";
  const double total = profile["total_s"].get<double>();
  char line[96];
  for (const char* name : kProfileStages) {
    const double s = profile["stages_s"][name].get<double>();
    std::snprintf(line, sizeof line, "%-12s %10.3f %7.1f %%\n", name, s, total > 0 ? 100 * s / total : 0.0);
    out += line;
  }
  std::snprintf(line, sizeof line, "%-12s %10.3f   (%.2f× real time)\n", "total", total,
                profile["realtime_factor"].get<double>());
  return out + line;
}

std::string SummaryJson(const Scene& scene, const RunResult& r, const std::string& controller,
                        const nlohmann::json& profile) {
  nlohmann::json j = {
      {"scene", scene.file},
      {"controller", controller},
      {"seed", scene.simulation.seed},
      {"status", ToString(r.status)},
      {"end_time_s", r.end_time_s},
      {"duration_s", scene.simulation.duration_s},
      {"simulated_s", r.simulated_s},
      {"wall_s", r.wall_s},
      {"realtime_factor", r.wall_s > 0 ? r.simulated_s / r.wall_s : 0.0},
      {"samples", r.sample_count},
      {"metrics", r.metrics},
      {"network",
       {{network::SensorLinkConfig::kName, r.sensor_to_controller},
        {network::ActuatorLinkConfig::kName, r.controller_to_actuator}}},
      {"updates_beyond_N1", r.updates_beyond_N1},
      {"vision", VisionSummary(scene, r)},
      {"updates_without_measurement", r.updates_without_measurement},
      {"warnings", r.warnings},
  };
  if (!profile.is_null()) j["profile"] = profile;
  return j.dump(2) + "\n";
}

}  // namespace twin::engine
