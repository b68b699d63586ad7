#include "engine/loop/closed_loop.h"

#include <algorithm>
#include <cassert>
#include <chrono>

#include "engine/loop/loop_state.h"
#include "engine/loop/metrics.h"
#include "engine/loop/run_warnings.h"
#include "engine/loop/sensing.h"

namespace twin::engine {

using core::SecondsToTicks;
using core::TicksToSeconds;
using Clock = std::chrono::steady_clock;
using vision::ExposureTiming;

namespace {

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

PlantRunOptions PlantOptions(const LoopConfig& c) {
  PlantRunOptions o;
  const std::vector<double>& x0 = c.simulation.initial_state;
  o.x0 = Eigen::Map<const Eigen::VectorXd>(x0.data(), static_cast<Eigen::Index>(x0.size()));
  o.physics_rate_hz = c.simulation.physics_rate_hz;
  o.fall_angle_rad = c.simulation.fall_angle_rad;
  o.divergence_norm = c.simulation.divergence_norm;
  o.seed = c.simulation.seed;
  return o;
}

control::SampledController MakeLoopController(const LoopConfig& c, const RunOptions& o) {
  const control::Design design = control::DesignController(c.design);
  if (o.law) return control::MakeController(o.law(c, design), design, c.design.sampling.N1);
  return control::MakeController(o.controller, design, c.design.sampling.N1);
}

}  // namespace

LoopState::LoopState(const LoopConfig& s, const RunOptions& o)
    : config(s),
      options(o),
      period_ns(SecondsToTicks(s.design.sampling.period_s)),
      end_ns(SecondsToTicks(s.simulation.duration_s)),
      sc_scale(s.network.sensor_to_controller.channel.scale),
      plant(MakePlant(s.plant, s.actuator, s.disturbance, PlantOptions(s))),
      controller(MakeLoopController(s, o)),
      sc(s.network.sensor_to_controller.channel, s.simulation.seed, network::SensorLinkConfig::kName),
      ca(s.network.controller_to_actuator.channel, s.simulation.seed, network::ActuatorLinkConfig::kName),
      sc_rx(s.network.sensor_to_controller.receiver),
      ca_rx(s.network.controller_to_actuator.receiver()),
      sc_effects(s.network.sensor_to_controller.channel.effects),
      ca_effects(s.network.controller_to_actuator.channel.effects),
      sensing(MakeSensing(s, SensingOptions{o.frame_sink && plant->Bodies(), o.render_threads, o.estimator,
                                            o.frame_sink && o.frames_y12, o.pacer != nullptr})) {
  if (s.sensing.velocity == VelocityEstimate::kKalman) {
    const control::SamplingSpec& sp = s.design.sampling;
    const control::Discretization disc =
        control::Discretize(s.design.plant.A, s.design.plant.B, sp.period_s, sp.tau_ca_nominal_s, sp.N2);
    const control::ExtendedSystem ext = control::BuildExtendedSystem(disc, sp.N1, sp.N2, sp.short_tail);
    const KalmanConfig& k = s.sensing.kalman;
    kalman.emplace(disc, ext, ProcessNoise(s.design.plant.A, sp.period_s, {k.accel_std[0], k.accel_std[1]}),
                   Eigen::Vector2d(k.position_std[0], k.position_std[1]));
  }
}

LoopState::~LoopState() = default;

void LoopState::Settle(bool all) {
  // below the frontier nothing is pending: a settled sample is final
  std::int64_t frontier = first_open_k + static_cast<std::int64_t>(open.size());
  if (!all) {
    if (!open.empty() && open.back().u.size() == 0) frontier = open.back().k;
    // paced, a command may still come for any sample whose update has passed
    if (options.pacer) {
      for (const SampleRecord& s : open) {
        if (s.u.size() == 0 && !s.ca_lost) {
          frontier = std::min(frontier, s.k);
          break;
        }
      }
    }
    if (!measurements_in_flight.empty()) frontier = std::min(frontier, measurements_in_flight.front());
    if (!commands_in_flight.empty()) frontier = std::min(frontier, commands_in_flight.front());
    if (const std::optional<std::int64_t> k = sensing->Exposing()) frontier = std::min(frontier, *k);
  }
  while (first_open_k < frontier) {
    SampleRecord& s = open.front();
    metrics.Add(s);
    ++result.sample_count;
    if (options.sample_sink) {
      // the clock is read only when profiled (RunOptions::profile)
      const Clock::time_point t0 = options.profile ? Clock::now() : Clock::time_point();
      options.sample_sink(s);
      if (options.profile) result.profile.outputs_s += Seconds(Clock::now() - t0);
    }
    if (options.keep_samples) result.samples.push_back(std::move(s));
    open.pop_front();
    ++first_open_k;
  }
  // no packet below the settled samples is in flight: their indices need not be
  // remembered for telling duplicates
  sc_rx.Forget(first_open_k);
  ca_rx.Forget(first_open_k);
}

void LoopState::RecordCompute(std::int64_t k, const network::TraceEntry& e) {
  if (options.compute_sink) options.compute_sink(k, e);
  if (options.keep_samples) result.compute_trace[k] = e;
}

void LoopState::EmitFrame(const SampleRecord& s, const CapturedFrame& frame, const rig::Pose& true_pose,
                          const rig::Pose& mid_exposure_pose) const {
  if (!options.frame_sink || s.u.size() == 0 || SecondsToTicks(s.t_s) >= end_ns) return;
  FrameView v;
  v.k = s.k;
  v.t_s = s.t_s;
  v.image = &frame.image;
  if (!frame.y12.empty()) v.y12 = &frame.y12;
  v.detection = &frame.detection;
  v.true_pose = true_pose;
  v.mid_exposure_pose = mid_exposure_pose;
  v.u = s.u;
  v.tau_sc_s = s.tau_sc_s;
  v.tau_ca_s = s.tau_ca_s;
  v.d = s.d;
  const auto start = std::chrono::steady_clock::now();
  options.frame_sink(v);
  video_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

namespace {

// s_k: the camera trigger or sensor; schedules s_{k+1}
void OnSample(LoopState& loop, const Event& e) {
  SampleRecord s;
  s.k = e.index;
  s.t_s = TicksToSeconds(e.time_ns);
  s.x_true = loop.plant->State();
  loop.open.push_back(std::move(s));
  loop.sensing->OnTrigger(loop, loop.open.back(), e.time_ns);
  const std::int64_t total = loop.end_ns / loop.period_ns + 1;
  if (loop.options.progress && e.index % std::max<std::int64_t>(1, total / 100) == 0) {
    loop.options.progress(static_cast<double>(e.index) / static_cast<double>(total));
  }
  const Tick next = (e.index + 1) * loop.period_ns;
  if (next <= loop.end_ns) {
    loop.queue.Push(next, EventType::kSample, e.index + 1);
    loop.queue.Push(next, EventType::kControl, e.index + 1);
  }
}

}  // namespace

namespace {

// the measurements taken before s_k into the filter; one taken at s_k itself (τsc = 0)
// waits for the next update
void FuseArrived(LoopState& loop, std::int64_t k) {
  auto& in = loop.to_fuse;
  const auto now = std::stable_partition(in.begin(), in.end(), [k](const control::Measurement& m) { return m.k < k; });
  if (now == in.begin()) return;
  for (auto it = in.begin(); it != now; ++it) loop.kalman->Fuse(it->k, it->x, loop.controller.log());
  in.erase(in.begin(), now);
  loop.filtered = control::Measurement{loop.kalman->j(), loop.kalman->estimate()};
}

}  // namespace

void OnControl(LoopState& loop, const Event& e) {
  const std::optional<control::Measurement>& received =
      loop.newest && loop.newest->k >= e.index ? loop.previous : loop.newest;
  // accept_all: a measurement still in flight may come older than the newest (one not
  // sent yet is newer than any sent)
  if (loop.sc_rx.policy() == network::ReceiverPolicy::kAcceptAll) {
    const auto& flying = loop.measurements_in_flight;
    loop.controller.Retain(flying.empty() ? e.index : flying.front());
  }
  // sensing.velocity: kalman: the controller fuses what has come before s_k and acts on
  // the filter's x̂ at the newest s_j
  if (loop.kalman) FuseArrived(loop, e.index);
  const std::optional<control::Measurement>& usable = loop.kalman ? loop.filtered : received;
  if (loop.options.pacer) return OnPacedControl(loop, e, usable);
  const bool timed = loop.config.simulation.controller_compute_time == ControllerComputeTime::kMeasured;
  const Clock::time_point start = timed ? Clock::now() : Clock::time_point();
  control::ControlUpdate upd = loop.controller.Update(e.index, usable ? &*usable : nullptr);
  const Tick compute_ns = timed ? SecondsToTicks(Seconds(Clock::now() - start)) : 0;
  SampleRecord& s = loop.Record(e.index);
  s.u = upd.u;
  s.d = upd.d;
  s.beyond_N1 = upd.beyond_N1;
  s.x_gain = upd.x_used;
  if (upd.used) {
    s.used_k = upd.used->k;
    s.x_used = upd.used->x;
  }
  loop.SendCommand(s, e.time_ns, e.time_ns, compute_ns);
  loop.sensing->AfterControl(loop, s);
}

namespace {

void OnImpulse(LoopState& loop, const Event& e) {
  CartPendulumBodies* bodies = loop.plant->Bodies();
  assert(bodies && "the scene loader allows impulses on the cart-pendulum only");
  bodies->ApplyPendulumImpulse(loop.config.disturbance.impulses[static_cast<size_t>(e.index)].angular_impulse_Nms);
}

}  // namespace

void Start(LoopState& loop) {
  loop.result.warnings = RunWarnings(loop.config);
  loop.queue.Push(0, EventType::kSample, 0);
  loop.queue.Push(0, EventType::kControl, 0);
  loop.queue.Push(loop.end_ns, EventType::kEnd, 0);
  const auto& impulses = loop.config.disturbance.impulses;
  for (size_t i = 0; i < impulses.size(); ++i) {
    loop.queue.Push(SecondsToTicks(impulses[i].time_s), EventType::kImpulse, static_cast<std::int64_t>(i));
  }
}

Ran RunEvents(LoopState& loop, bool pause) {
  const std::atomic<bool>* stop = loop.options.stop;
  const bool timed = loop.options.profile;
  auto now = [timed] { return timed ? Clock::now() : Clock::time_point(); };
  Pacer::Command received;
  for (;;) {
    if (loop.queue.empty()) return Ran::kEnded;
    if (stop && stop->load(std::memory_order_relaxed)) return Ran::kStopped;
    if (loop.options.pacer && loop.options.pacer->WaitUntil(loop.queue.next_time_ns(), received)) {
      received.at_ns = std::max(received.at_ns, loop.plant->now());
      loop.plant->AdvanceTo(received.at_ns);
      if (loop.plant->status() != RunStatus::kOk) return Ran::kEnded;
      if (!OnCommandReceived(loop, received)) loop.options.pacer->Refused(received.k);
      loop.Settle(false);
      continue;
    }
    const Event e = loop.queue.Pop();
    const Clock::time_point t0 = now();
    // a frame's sending and a replayed packet's arrival (index < 0) read nothing of the
    // plant: their instants are no step boundary (the integration is the one without
    // such events)
    const bool replayed = e.type == EventType::kMeasurementArrival && e.index < 0;
    if (e.type != EventType::kFrameSent && !replayed) loop.plant->AdvanceTo(e.time_ns);
    const Clock::time_point t1 = now();
    StageProfile& p = loop.result.profile;
    p.physics_s += Seconds(t1 - t0);
    if (loop.plant->status() != RunStatus::kOk) return Ran::kEnded;
    if (pause && e.type == EventType::kControl) {
      loop.paused = e;
      return Ran::kPaused;
    }
    double* stage = &p.loop_s;
    switch (e.type) {
      case EventType::kSample: OnSample(loop, e); break;
      case EventType::kExposure: loop.sensing->OnExposure(loop, e.index); break;
      case EventType::kFrameSent: loop.sensing->OnFrameSent(loop, e.index); break;
      case EventType::kControl: OnControl(loop, e), stage = &p.control_s; break;
      case EventType::kMeasurementArrival: OnMeasurementArrival(loop, e), stage = &p.network_s; break;
      case EventType::kCommandArrival: OnCommandArrival(loop, e), stage = &p.network_s; break;
      case EventType::kImpulse: OnImpulse(loop, e), stage = &p.physics_s; break;
      case EventType::kEnd: return Ran::kEnded;
    }
    *stage += Seconds(now() - t1);
    loop.Settle(false);
  }
}

namespace {

// the loop's share is what the sensing handlers spent beyond the camera, the
// estimator and the frame sink, which they account for themselves
void SplitProfile(LoopState& loop) {
  StageProfile& p = loop.result.profile;
  const ExposureTiming camera = loop.sensing->CameraTiming();
  p.render_s = camera.render_s;
  p.sensor_s = camera.sensor_s;
  for (double c : loop.result.measured_compute_s) p.estimator_s += c;
  p.video_s = loop.video_s;
  p.loop_s = std::max(0.0, p.loop_s - p.render_s - p.sensor_s - p.estimator_s - p.video_s);
}

}  // namespace

void End(LoopState& loop, Ran ran) {
  SplitProfile(loop);
  RunResult& r = loop.result;
  const Plant& plant = *loop.plant;
  r.status = ran == Ran::kStopped          ? RunStatus::kInterrupted
             : ran == Ran::kControllerLost ? RunStatus::kControllerLost
                                           : plant.status();
  loop.sensing->Flush(loop);
  const bool at_now =
      r.status == RunStatus::kOk || r.status == RunStatus::kInterrupted || r.status == RunStatus::kControllerLost;
  // a reported time is the double nearest its whole nanoseconds: 30 s reads 30, not the
  // 30.000000000000004 of ticks × 1e-9
  const Tick end_ns = at_now ? std::min(plant.now(), loop.end_ns) : plant.status_time();
  r.end_time_s = static_cast<double>(end_ns) / static_cast<double>(core::kTicksPerSecond);
  r.simulated_s = r.end_time_s;
  // a sample taken at the failure instant has no control update; drop incomplete rows
  while (!loop.open.empty() && loop.open.back().u.size() == 0) loop.open.pop_back();
  loop.Settle(true);
  r.updates_beyond_N1 = loop.controller.updates_beyond_N1();
  r.updates_without_measurement = loop.controller.updates_without_measurement();
  r.metrics = loop.metrics.Metrics();
  r.measurement_errors = loop.metrics.errors();
  r.sensor_to_controller_effects = loop.sc_effects.counts();
  r.controller_to_actuator_effects = loop.ca_effects.counts();
  if (loop.config.network.sensor_to_controller.channel.effects.replay) r.replay = loop.replay_counts;
  if (loop.kalman) r.kalman = loop.kalman->counts();
  r.tau_sc = loop.metrics.TauSc();
  r.tau_ca = loop.metrics.TauCa();
}

RunResult RunClosedLoop(const LoopConfig& config, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  LoopState loop(config, options);
  Start(loop);
  Ran ran;
  try {
    ran = RunEvents(loop, false);
  } catch (const NoCommand& lost) {
    ran = lost.stopped ? Ran::kStopped : Ran::kControllerLost;
  }
  End(loop, ran);
  if (options.progress) options.progress(1.0);
  loop.result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return std::move(loop.result);
}

}  // namespace twin::engine
