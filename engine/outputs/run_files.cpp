#include "engine/outputs/run_files.h"

#include "engine/outputs/json_types.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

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

// Row::bits: which vectors a row has (those of the state's or the input's size; the
// others are empty fields) and its flags
enum : std::uint16_t {
  kHasTrue = 1 << 0,
  kHasMeasured = 1 << 1,
  kHasUsed = 1 << 2,
  kHasGain = 1 << 3,
  kHasU = 1 << 4,
  kFlagDetected = 1 << 5,
  kFlagScLost = 1 << 6,
  kFlagScRejected = 1 << 7,
  kFlagCaLost = 1 << 8,
  kFlagCaRejected = 1 << 9,
  kFlagBeyondN1 = 1 << 10,
};

std::uint16_t Pack(const Eigen::VectorXd& v, Eigen::Index n, std::uint16_t has, std::vector<double>& values) {
  if (v.size() != n) return 0;
  values.insert(values.end(), v.data(), v.data() + n);
  return has;
}

// n fields, each the next value when the row has the vector
void Fields(std::string& out, bool has, Eigen::Index n, const double*& value) {
  for (Eigen::Index i = 0; i < n; ++i) {
    out += ',';
    if (has) Num(out, *value++);
  }
}

}  // namespace

std::vector<std::string> SamplesCsvColumns(const Scene& scene) {
  const std::vector<std::string> names = StateNames(scene);
  std::vector<std::string> columns = {"k", "t_s"};
  for (const char* prefix : {"", "meas_", "used_", "gain_"})
    for (const auto& name : names) columns.push_back(prefix + name);
  columns.emplace_back("used_k");
  const Eigen::Index m = scene.design.plant.B.cols();
  for (Eigen::Index i = 0; i < m; ++i) columns.push_back(m == 1 ? "u" : "u" + std::to_string(i + 1));
  for (const char* c : {"d", "processing_s", "tau_sc_s", "tau_ca_s", "detected", "sc_lost", "sc_rejected", "ca_lost",
                        "ca_rejected", "beyond_N1"})
    columns.emplace_back(c);
  return columns;
}

struct SamplesCsvWriter::Background {
  std::mutex mutex;
  std::condition_variable changed;
  Block handed;
  bool full = false, stop = false;
  std::exception_ptr error;
  std::thread thread;
};

SamplesCsvWriter::SamplesCsvWriter(const Scene& scene, std::ostream& out, bool background) : out_(out) {
  n_ = scene.design.plant.A.rows();
  m_ = scene.design.plant.B.cols();
  for (const std::string& column : SamplesCsvColumns(scene)) buffer_ += (buffer_.empty() ? "" : ",") + column;
  buffer_ += '\n';
  if (background) {
    background_ = std::make_unique<Background>();
    background_->thread = std::thread([this] { Work(); });
  }
}

SamplesCsvWriter::~SamplesCsvWriter() {
  if (!background_) return;
  {
    const std::lock_guard<std::mutex> lock(background_->mutex);
    background_->stop = true;
  }
  background_->changed.notify_all();
  background_->thread.join();
}

void SamplesCsvWriter::Add(const SampleRecord& s) {
  std::uint16_t bits = Pack(s.x_true, n_, kHasTrue, block_.values) |
                       Pack(s.x_measured, n_, kHasMeasured, block_.values) |
                       Pack(s.x_used, n_, kHasUsed, block_.values) | Pack(s.x_gain, n_, kHasGain, block_.values) |
                       Pack(s.u, m_, kHasU, block_.values);
  if (s.detected) bits |= kFlagDetected;
  if (s.sc_lost) bits |= kFlagScLost;
  if (s.sc_rejected) bits |= kFlagScRejected;
  if (s.ca_lost) bits |= kFlagCaLost;
  if (s.ca_rejected) bits |= kFlagCaRejected;
  if (s.beyond_N1) bits |= kFlagBeyondN1;
  block_.rows.push_back({s.k, s.used_k, s.t_s, s.processing_s, s.tau_sc_s, s.tau_ca_s, s.d, bits});
  if (block_.rows.size() < kBlockRows) return;
  if (background_) {
    Hand(block_);
  } else {
    Write(block_);
    block_.Clear();
  }
}

void SamplesCsvWriter::Write(const Block& block) {
  std::string& out = buffer_;
  const double* value = block.values.data();
  for (const Row& r : block.rows) {
    out += std::to_string(r.k);
    out += ',';
    Num(out, r.t_s);
    Fields(out, r.bits & kHasTrue, n_, value);
    Fields(out, r.bits & kHasMeasured, n_, value);
    Fields(out, r.bits & kHasUsed, n_, value);
    Fields(out, r.bits & kHasGain, n_, value);
    out += ',' + std::to_string(r.used_k);
    Fields(out, r.bits & kHasU, m_, value);
    out += ',' + std::to_string(r.d) + ',';
    Num(out, r.processing_s);
    out += ',';
    if (r.tau_sc_s >= 0) Num(out, r.tau_sc_s);
    out += ',';
    if (r.tau_ca_s >= 0) Num(out, r.tau_ca_s);
    for (std::uint16_t f : {kFlagDetected, kFlagScLost, kFlagScRejected, kFlagCaLost, kFlagCaRejected, kFlagBeyondN1})
      out += r.bits & f ? ",1" : ",0";
    out += '\n';
    if (buffer_.size() >= kFlushBytes) Drain();
  }
}

void SamplesCsvWriter::Drain() {
  out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
}

void SamplesCsvWriter::Hand(Block& block) {
  std::unique_lock<std::mutex> lock(background_->mutex);
  background_->changed.wait(lock, [&] { return !background_->full; });
  std::swap(background_->handed, block);
  background_->full = true;
  lock.unlock();
  background_->changed.notify_all();
  block.Clear();
}

void SamplesCsvWriter::Work() {
  std::unique_lock<std::mutex> lock(background_->mutex);
  for (;;) {
    background_->changed.wait(lock, [&] { return background_->full || background_->stop; });
    if (!background_->full) return;
    lock.unlock();
    if (!background_->error) {
      try {
        Write(background_->handed);
      } catch (...) {
        background_->error = std::current_exception();
      }
    }
    lock.lock();
    background_->full = false;
    background_->changed.notify_all();
  }
}

void SamplesCsvWriter::Flush() {
  if (background_) {
    if (!block_.rows.empty()) Hand(block_);
    std::unique_lock<std::mutex> lock(background_->mutex);
    background_->changed.wait(lock, [&] { return !background_->full; });
    if (background_->error) std::rethrow_exception(background_->error);
  } else {
    Write(block_);
    block_.Clear();
  }
  Drain();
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
nlohmann::json MeasurementError(std::int64_t n, const std::string& against, const ErrorStat& theta_rad,
                                const ErrorStat& alpha_m) {
  auto json = [n](const ErrorStat& s) -> nlohmann::json {
    if (n == 0) return nullptr;
    return {{"bias", s.sum / n}, {"rms", std::sqrt(s.sum2 / n)}, {"max", s.max_abs}};
  };
  return {{"frames", n}, {"against", against}, {"theta_rad", json(theta_rad)}, {"alpha_m", json(alpha_m)}};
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
  const MeasurementErrors& e = r.measurement_errors;
  j["measurement_error"] = MeasurementError(e.frames, "the true state at the trigger s_k", e.theta_rad, e.alpha_m);
  const EncoderConfig& enc = scene.sensing.encoder;
  std::ostringstream against;
  against << "the reading at s_k of encoders of " << enc.counts_per_rev << " counts/rev and " << enc.counts_per_m
          << " counts/m (sensing.encoder)";
  j["measurement_error_against_encoder"] =
      MeasurementError(e.frames, against.str(), e.theta_vs_encoder_rad, e.alpha_vs_encoder_m);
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
        {network::ActuatorLinkConfig::kName, r.controller_to_actuator},
        {"tau_sc", r.tau_sc},
        {"tau_ca", r.tau_ca}}},
      {"updates_beyond_N1", r.updates_beyond_N1},
      {"vision", VisionSummary(scene, r)},
      {"updates_without_measurement", r.updates_without_measurement},
      {"warnings", r.warnings},
  };
  if (!profile.is_null()) j["profile"] = profile;
  // the links' effects, where the scene has some (network/channel_effects.h)
  for (const auto& [name, effects] : {std::pair{network::SensorLinkConfig::kName, &r.sensor_to_controller_effects},
                                      std::pair{network::ActuatorLinkConfig::kName, &r.controller_to_actuator_effects}})
    if (!effects->empty()) j["network"][name]["effects"] = *effects;
  if (r.replay) j["network"][network::SensorLinkConfig::kName]["replay"] = *r.replay;
  if (r.kalman) j["kalman"] = *r.kalman;
  return j.dump(2) + "\n";
}

}  // namespace twin::engine
