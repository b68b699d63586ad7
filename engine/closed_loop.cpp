#include "engine/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "control/sampled_controller.h"
#include "engine/bullet_plant.h"
#include "engine/event_queue.h"
#include "engine/linear_plant.h"
#include "engine/network_report.h"
#include "engine/vision_pipeline.h"
#include "network/channel.h"
#include "network/random.h"

namespace twin::engine {
namespace {

using network::SecondsToTicks;
using network::TicksToSeconds;

std::unique_ptr<Plant> MakePlant(const Scene& scene) {
  const Eigen::VectorXd x0 = Eigen::Map<const Eigen::VectorXd>(scene.simulation.initial_state.data(),
                                                               static_cast<Eigen::Index>(scene.simulation.initial_state.size()));
  if (scene.plant.kind == PlantConfig::Kind::kCartPendulum) {
    BulletPlantOptions o;
    o.params = scene.plant.pendulum;
    o.actuator = scene.actuator;
    o.force = scene.disturbance.force;
    o.physics_rate_hz = scene.simulation.physics_rate_hz;
    o.fall_angle_rad = scene.simulation.fall_angle_rad;
    o.seed = scene.simulation.seed;
    return std::make_unique<BulletCartPendulum>(o, x0);
  }
  return std::make_unique<LinearPlant>(scene.plant.lti, scene.disturbance.w, x0, scene.simulation.divergence_norm);
}

control::ControlLaw Law(ControllerKind c) {
  switch (c) {
    case ControllerKind::kPredictor: return control::ControlLaw::kPredictor;
    case ControllerKind::kLqr: return control::ControlLaw::kLqr;
    case ControllerKind::kNonPredictive: return control::ControlLaw::kNonPredictive;
  }
  return control::ControlLaw::kPredictor;
}

}  // namespace

RunResult RunClosedLoop(const Scene& scene, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const control::Design design = control::DesignController(scene.design);
  const control::SamplingSpec& sampling = scene.design.sampling;
  const Tick period_ns = SecondsToTicks(sampling.period_s);
  const Tick end_ns = SecondsToTicks(scene.simulation.duration_s);
  const std::uint64_t seed = scene.simulation.seed;

  std::unique_ptr<Plant> plant = MakePlant(scene);
  control::SampledController controller(Law(options.controller), design, sampling.N1);
  network::Channel sc(scene.network.sensor_to_controller.channel, seed, kSensorToController);
  network::Channel ca(scene.network.controller_to_actuator.channel, seed, kControllerToActuator);
  network::Receiver sc_rx(scene.network.sensor_to_controller.receiver);
  network::Receiver ca_rx(scene.network.controller_to_actuator.receiver);
  std::unique_ptr<network::DelayModel> processing = network::MakeDelayModel(scene.sensing.processing_delay);
  network::Rng processing_rng(seed, "sensing/processing");
  network::Rng noise_rng(seed, "sensing/noise");

  const bool vision_sensing = scene.sensing.source == SensingConfig::Source::kVision;
  std::unique_ptr<VisionPipeline> camera;
  if (vision_sensing || (options.frame_sink && scene.plant.kind == PlantConfig::Kind::kCartPendulum)) {
    camera = std::make_unique<VisionPipeline>(scene, seed);
  }
  const ComputeTimeConfig& compute = scene.vision.compute_time;
  std::unique_ptr<network::DelayModel> compute_model;
  if (compute.mode == ComputeTimeConfig::Mode::kModel) compute_model = network::MakeDelayModel(compute.model);
  network::Rng compute_rng(seed, "vision/compute");
  const std::vector<double> subframes = camera ? camera->SubframeOffsets() : std::vector<double>{};
  std::vector<vision::BenchPose> exposure_poses;
  CapturedFrame pending_frame;  // ground truth: rendered at s_k, shown after the update

  // a delay sweep scales all of τsc: processing or camera latency and compute time too
  const double sc_scale = scene.network.sensor_to_controller.channel.scale;
  RunResult r;
  double sc_extra_max_s = processing->Bounds().max_s;
  if (vision_sensing) {
    sc_extra_max_s = camera->camera_latency_s() + (compute_model ? compute_model->Bounds().max_s : compute.offset_s);
  }
  sc_extra_max_s *= sc_scale;
  r.warnings = CheckDelayBounds(scene, sc.Bounds(), ca.Bounds(), sc_extra_max_s);

  EventQueue queue;
  queue.Push(0, EventType::kSample, 0);
  queue.Push(0, EventType::kControl, 0);
  queue.Push(end_ns, EventType::kEnd, 0);
  for (size_t i = 0; i < scene.disturbance.impulses.size(); ++i) {
    queue.Push(SecondsToTicks(scene.disturbance.impulses[i].time_s), EventType::kImpulse, static_cast<std::int64_t>(i));
  }

  std::map<std::int64_t, Eigen::VectorXd> in_flight_measurements;  // sent, not yet arrived
  std::map<std::int64_t, Eigen::VectorXd> in_flight_commands;
  control::Measurement newest;
  bool have_measurement = false;
  const std::int64_t total_samples = end_ns / period_ns + 1;
  const std::int64_t progress_every = std::max<std::int64_t>(1, total_samples / 100);
  auto record = [&](std::int64_t k) -> SampleRecord& { return r.samples[static_cast<size_t>(k)]; };

  // the sensor's packet for sample s: on the channel at sent_ns with the sender's delay
  auto send_measurement = [&](SampleRecord& s, Tick sent_ns, Tick extra_ns, bool lost_before) {
    const network::Transmission t = sc.Send(s.k, sent_ns, extra_ns);
    ++r.sensor_to_controller.sent;
    if (t.lost || lost_before) {
      s.sc_lost = true;
      ++r.sensor_to_controller.lost;
      return;
    }
    s.tau_sc_s = TicksToSeconds(t.arrival_ns()) - s.t_s;
    r.sensor_to_controller.overtaking += t.overtook;
    in_flight_measurements[s.k] = s.x_measured;
    queue.Push(t.arrival_ns(), EventType::kMeasurementArrival, s.k);
  };
  auto emit_frame = [&](const SampleRecord& s, const CapturedFrame& frame) {
    // one frame per sampling period of the run: none at the end instant itself
    if (!options.frame_sink || s.u.size() == 0 || SecondsToTicks(s.t_s) >= end_ns) return;
    FrameView v;
    v.k = s.k;
    v.t_s = s.t_s;
    v.image = &frame.image;
    v.detection = &frame.detection;
    v.x_true = s.x_true;
    v.u = s.u;
    v.tau_sc_s = s.tau_sc_s;
    v.tau_ca_s = s.tau_ca_s;
    v.d = s.d;
    options.frame_sink(v);
  };

  bool done = false;
  while (!queue.empty() && !done) {
    const Event e = queue.Pop();
    plant->AdvanceTo(e.time_ns);
    if (plant->status() != RunStatus::kOk) break;
    switch (e.type) {
      case EventType::kSample: {
        SampleRecord s;
        s.k = e.index;
        s.t_s = TicksToSeconds(e.time_ns);
        s.x_true = plant->State();
        if (vision_sensing) {
          exposure_poses.clear();
          for (size_t i = 0; i < subframes.size(); ++i) {
            queue.Push(e.time_ns + SecondsToTicks(subframes[i]), EventType::kExposure, e.index);
          }
        } else {
          s.x_measured = s.x_true;
          for (size_t i = 0; i < scene.sensing.noise_std.size(); ++i) {
            if (scene.sensing.noise_std[i] > 0) s.x_measured(static_cast<Eigen::Index>(i)) += noise_rng.Normal(0.0, scene.sensing.noise_std[i]);
          }
          const network::DelayDraw p = processing->Draw(e.index, processing_rng);
          s.processing_s = p.delay_s;
          send_measurement(s, e.time_ns, SecondsToTicks(p.delay_s * sc_scale), p.lost);
          if (camera) {
            // poses over the exposure extrapolated from x(s_k): no extra plant events
            std::vector<vision::BenchPose> poses;
            for (double dt : subframes) poses.push_back({s.x_true(0) + s.x_true(2) * dt, s.x_true(1) + s.x_true(3) * dt});
            pending_frame = camera->Capture(poses, s.t_s);
          }
        }
        r.samples.push_back(std::move(s));
        if (options.progress && e.index % progress_every == 0) options.progress(static_cast<double>(e.index) / total_samples);
        const Tick next = (e.index + 1) * period_ns;
        if (next <= end_ns) {
          queue.Push(next, EventType::kSample, e.index + 1);
          queue.Push(next, EventType::kControl, e.index + 1);
        }
        break;
      }
      case EventType::kExposure: {
        exposure_poses.push_back(plant->Pose());
        if (exposure_poses.size() < subframes.size()) break;
        SampleRecord& s = record(e.index);
        CapturedFrame frame = camera->Capture(exposure_poses, s.t_s);
        ++r.frames;
        r.measured_compute_s.push_back(frame.compute_s);
        double compute_s = compute.offset_s + frame.compute_s * compute.scale;
        if (compute.mode == ComputeTimeConfig::Mode::kModel) {
          compute_s = compute_model->Draw(e.index, compute_rng).delay_s;
        } else if (compute.mode == ComputeTimeConfig::Mode::kReplay) {
          const auto it = compute.replay->find(e.index);
          if (it == compute.replay->end()) {
            throw network::NetworkError("the replayed compute-time trace has no row for frame k = " + std::to_string(e.index));
          }
          compute_s = TicksToSeconds(it->second.delay_ns);
        }
        s.processing_s = compute_s;
        r.compute_trace[e.index] = network::TraceEntry{false, SecondsToTicks(compute_s)};
        compute_s *= sc_scale;
        const Tick sent_ns = SecondsToTicks(s.t_s + camera->camera_latency_s() * sc_scale);
        if (frame.state) {
          s.x_measured = Eigen::Vector4d(frame.state->alpha_m, frame.state->theta_rad, frame.state->alpha_dot_mps,
                                         frame.state->theta_dot_radps);
          send_measurement(s, sent_ns, SecondsToTicks(compute_s), false);
        } else {
          s.detected = false;
          ++r.frames_without_detection;
        }
        emit_frame(s, frame);
        break;
      }
      case EventType::kControl: {
        const control::ControlUpdate upd = controller.Update(e.index, have_measurement ? &newest : nullptr);
        SampleRecord& s = record(e.index);
        s.u = upd.u;
        s.d = upd.d;
        s.beyond_N1 = upd.beyond_N1;
        s.x_gain = upd.x_used;
        if (have_measurement) {
          s.used_k = newest.k;
          s.x_used = newest.x;
        }
        const network::Transmission t = ca.Send(e.index, e.time_ns);
        ++r.controller_to_actuator.sent;
        if (t.lost) {
          s.ca_lost = true;
          ++r.controller_to_actuator.lost;
        } else {
          s.tau_ca_s = TicksToSeconds(t.arrival_ns() - e.time_ns);
          r.controller_to_actuator.overtaking += t.overtook;
          in_flight_commands[e.index] = upd.u;
          queue.Push(t.arrival_ns(), EventType::kCommandArrival, e.index);
        }
        if (camera && !vision_sensing) emit_frame(s, pending_frame);
        break;
      }
      case EventType::kMeasurementArrival: {
        auto it = in_flight_measurements.find(e.index);
        if (sc_rx.OnArrival(e.index) == network::Verdict::kAccepted) {
          ++r.sensor_to_controller.accepted;
          newest.k = e.index;
          newest.x = it->second;
          have_measurement = true;
        } else {
          ++r.sensor_to_controller.rejected;
          record(e.index).sc_rejected = true;
        }
        in_flight_measurements.erase(it);
        break;
      }
      case EventType::kCommandArrival: {
        auto it = in_flight_commands.find(e.index);
        if (ca_rx.OnArrival(e.index) == network::Verdict::kAccepted) {
          ++r.controller_to_actuator.accepted;
          plant->SetInput(it->second);
        } else {
          ++r.controller_to_actuator.rejected;
          record(e.index).ca_rejected = true;
        }
        in_flight_commands.erase(it);
        break;
      }
      case EventType::kImpulse:
        plant->ApplyPendulumImpulse(scene.disturbance.impulses[static_cast<size_t>(e.index)].angular_impulse_Nms);
        break;
      case EventType::kEnd:
        done = true;
        break;
    }
  }

  r.status = plant->status();
  r.end_time_s = TicksToSeconds(r.status == RunStatus::kOk ? std::min(plant->now(), end_ns) : plant->status_time());
  r.simulated_s = r.end_time_s;
  // a sample taken at the failure instant has no control update; drop incomplete rows
  while (!r.samples.empty() && r.samples.back().u.size() == 0) r.samples.pop_back();
  r.updates_beyond_N1 = controller.updates_beyond_N1();
  r.updates_without_measurement = controller.updates_without_measurement();
  r.metrics = ComputeMetrics(r.samples);
  if (options.progress) options.progress(1.0);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

RunMetrics ComputeMetrics(const std::vector<SampleRecord>& samples) {
  RunMetrics m;
  if (samples.empty()) return m;
  const double n = static_cast<double>(samples.size());
  const bool has_angle = samples.front().x_true.size() >= 2;
  double sa = 0, sa2 = 0, st = 0, st2 = 0, su2 = 0;
  for (const SampleRecord& s : samples) {
    const double a = s.x_true(0), th = has_angle ? s.x_true(1) : 0.0;
    sa += a;
    sa2 += a * a;
    st += th;
    st2 += th * th;
    su2 += s.u.squaredNorm();
    m.max_abs_theta_rad = std::max(m.max_abs_theta_rad, std::abs(th));
  }
  m.MCP_m = sa / n;
  m.SCP_m = std::sqrt(std::max(0.0, sa2 / n - m.MCP_m * m.MCP_m));
  m.MPA_rad = st / n;
  m.SPA_rad = std::sqrt(std::max(0.0, st2 / n - m.MPA_rad * m.MPA_rad));
  m.rms_alpha_m = std::sqrt(sa2 / n);
  m.rms_theta_rad = std::sqrt(st2 / n);
  m.control_effort_rms = std::sqrt(su2 / n);
  m.final_state_norm = samples.back().x_true.norm();
  return m;
}

namespace {

std::vector<std::string> StateNames(const Scene& scene) {
  if (scene.plant.kind == PlantConfig::Kind::kCartPendulum) return {"alpha_m", "theta_rad", "alpha_dot_mps", "theta_dot_radps"};
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i < scene.design.plant.A.rows(); ++i) names.push_back("x" + std::to_string(i + 1));
  return names;
}

void Num(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  out += buf;
}

void Vec(std::string& out, const Eigen::VectorXd& v, Eigen::Index n) {
  for (Eigen::Index i = 0; i < n; ++i) {
    out += ',';
    if (v.size() == n) Num(out, v(i));
  }
}

}  // namespace

std::string SamplesCsv(const Scene& scene, const RunResult& r) {
  const std::vector<std::string> names = StateNames(scene);
  const Eigen::Index n = static_cast<Eigen::Index>(names.size());
  const Eigen::Index m = scene.design.plant.B.cols();
  std::string out = "k,t_s";
  for (const char* prefix : {"", "meas_", "used_", "gain_"})
    for (const auto& name : names) out += "," + std::string(prefix) + name;
  out += ",used_k";
  for (Eigen::Index i = 0; i < m; ++i) out += m == 1 ? ",u" : ",u" + std::to_string(i + 1);
  out += ",d,processing_s,tau_sc_s,tau_ca_s,detected,sc_lost,sc_rejected,ca_lost,ca_rejected,beyond_N1\n";
  for (const SampleRecord& s : r.samples) {
    out += std::to_string(s.k);
    out += ',';
    Num(out, s.t_s);
    Vec(out, s.x_true, n);
    Vec(out, s.x_measured, n);
    Vec(out, s.x_used, n);
    Vec(out, s.x_gain, n);
    out += ',' + std::to_string(s.used_k);
    Vec(out, s.u, m);
    out += ',' + std::to_string(s.d) + ',';
    Num(out, s.processing_s);
    out += ',';
    if (s.tau_sc_s >= 0) Num(out, s.tau_sc_s);
    out += ',';
    if (s.tau_ca_s >= 0) Num(out, s.tau_ca_s);
    for (bool f : {s.detected, s.sc_lost, s.sc_rejected, s.ca_lost, s.ca_rejected, s.beyond_N1}) out += f ? ",1" : ",0";
    out += '\n';
  }
  return out;
}

nlohmann::json VisionSummary(const Scene& scene, const RunResult& r) {
  if (scene.sensing.source != SensingConfig::Source::kVision) return nullptr;
  static const char* kModes[] = {"measured", "model", "replay"};
  nlohmann::json j = {{"frames", r.frames},
                      {"frames_without_detection", r.frames_without_detection},
                      {"camera_latency_s", scene.camera.latency_s()},
                      {"compute_time_mode", kModes[static_cast<int>(scene.vision.compute_time.mode)]}};
  std::vector<double> c = r.measured_compute_s;
  if (!c.empty()) {
    std::sort(c.begin(), c.end());
    auto q = [&](double f) { return c[static_cast<size_t>(f * (c.size() - 1))]; };
    j["measured_compute_s"] = {{"min", c.front()}, {"median", q(0.5)}, {"p90", q(0.9)}, {"p99", q(0.99)}, {"max", c.back()}};
  }
  return j;
}

std::string SummaryJson(const Scene& scene, const RunResult& r, ControllerKind controller) {
  auto link = [](const LinkCounters& c) {
    return nlohmann::json{{"sent", c.sent}, {"lost", c.lost}, {"accepted", c.accepted}, {"rejected", c.rejected}, {"overtaking", c.overtaking}};
  };
  const RunMetrics& m = r.metrics;
  nlohmann::json j = {
      {"scene", scene.file},
      {"controller", ToString(controller)},
      {"seed", scene.simulation.seed},
      {"status", ToString(r.status)},
      {"end_time_s", r.end_time_s},
      {"duration_s", scene.simulation.duration_s},
      {"simulated_s", r.simulated_s},
      {"wall_s", r.wall_s},
      {"realtime_factor", r.wall_s > 0 ? r.simulated_s / r.wall_s : 0.0},
      {"samples", r.samples.size()},
      {"metrics",
       {{"MCP_m", m.MCP_m}, {"SCP_m", m.SCP_m}, {"MPA_rad", m.MPA_rad}, {"SPA_rad", m.SPA_rad},
        {"rms_theta_rad", m.rms_theta_rad}, {"max_abs_theta_rad", m.max_abs_theta_rad}, {"rms_alpha_m", m.rms_alpha_m},
        {"control_effort_rms", m.control_effort_rms}, {"final_state_norm", m.final_state_norm}}},
      {"network", {{kSensorToController, link(r.sensor_to_controller)}, {kControllerToActuator, link(r.controller_to_actuator)}}},
      {"updates_beyond_N1", r.updates_beyond_N1},
      {"vision", VisionSummary(scene, r)},
      {"updates_without_measurement", r.updates_without_measurement},
      {"warnings", r.warnings},
  };
  return j.dump(2) + "\n";
}

}  // namespace twin::engine
