// The closed loop of Fig. 1, driven by one event queue (event_queue.h):
//
//   s_k = kΔ        the sensing strategy (sensing.h) takes x(s_k): ground truth sends
//                   it at once with its processing time D_k as the sender's delay;
//                   vision schedules the exposure's sub-frame instants, forms the
//                   frame after the last one and runs the estimator. Its packet leaves
//                   at s_k + camera latency (exposure, readout, GigE transfer) with the
//                   compute time (measured, model or replay: compute_time.h) as the
//                   sender's delay
//   ξ_k = s_k + τsc(k)   the controller's receiver accepts or rejects it (stale, Fig. 2)
//   s_k             the controller (control/controller.h) computes u_k from the newest
//                   accepted measurement and sends it on controller→actuator
//   t_k = s_k + τca(k)   the actuator applies u_k from t_k on (event-driven), unless stale
//
// The plant is advanced to each event's time before the event acts. The loop reads
// the wall clock for the run's total wall time and, with vision, around the
// estimator (compute_time mode `measured` makes that time part of τsc, so such runs
// do not repeat byte for byte; every other mode does, for a scene and seed).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/controller.h"
#include "engine/loop/kalman_velocity.h"
#include "engine/loop/loop_config.h"
#include "engine/plant/plant.h"
#include "network/delay_model.h"
#include "vision/estimate/estimator.h"

namespace cv {
class Mat;
}

namespace twin::engine {

struct SampleRecord {
  std::int64_t k = 0;
  double t_s = 0;
  Eigen::VectorXd x_true;      // x(s_k)
  Eigen::VectorXd x_measured;  // what the sensor sent at s_k
  // what the link delivers where its effects (quantizer, deception) changed the packet;
  // empty where they did not: the packet as sent
  Eigen::VectorXd x_received, u_received;
  const Eigen::VectorXd& x_delivered() const { return x_received.size() ? x_received : x_measured; }
  const Eigen::VectorXd& u_delivered() const { return u_received.size() ? u_received : u; }
  std::int64_t used_k = -1;  // j: newest accepted measurement at s_k (-1: none)
  Eigen::VectorXd x_used;    // x(s_j) as received; empty when none
  Eigen::VectorXd x_gain;    // the state the gain acted on (x̂(s_{k-1}) for the predictor)
  Eigen::VectorXd u;         // u_k
  int d = -1;
  double processing_s = 0;  // D_k, or the vision compute time that entered τsc
  bool detected = true;     // vision: the frame was taken and gave an estimate
  double tau_sc_s = -1;     // ξ_k - s_k; -1 when lost
  double tau_ca_s = -1;     // t_k - s_k; -1 when lost
  bool sc_lost = false, sc_rejected = false, ca_lost = false, ca_rejected = false, beyond_N1 = false;
};

struct LinkCounters {
  std::int64_t sent = 0, lost = 0, accepted = 0, rejected = 0, overtaking = 0, held = 0;
};

struct RunMetrics {
  // Section VII indices over the samples: mean/std of the first state (the cart
  // position α) and the second (the pendulum angle θ)
  double MCP_m = 0, SCP_m = 0, MPA_rad = 0, SPA_rad = 0;
  double rms_theta_rad = 0, max_abs_theta_rad = 0, rms_alpha_m = 0;
  double control_effort_rms = 0;  // RMS of u over the samples
  double final_state_norm = 0;
};

// The camera's estimate of x(s_k) against the truth at the trigger s_k, over the
// frames with a detection: sums for the bias and RMS, and the largest error.
struct ErrorStat {
  double sum = 0, sum2 = 0, max_abs = 0;
  void Add(double e) { sum += e, sum2 += e * e, max_abs = std::max(max_abs, std::abs(e)); }
};
// The realized delays of one direction over the samples whose packet was not lost
// (accepted or rejected), s: quantiles of the sorted values (index ⌊q (n-1)⌋).
struct DelayStats {
  std::int64_t packets = 0;  // not lost (a delay is drawn at sending: one due after the end counts)
  double min_s = 0, median_s = 0, p90_s = 0, p99_s = 0, max_s = 0;
};

struct MeasurementErrors {
  std::int64_t frames = 0;
  ErrorStat theta_rad, alpha_m;  // against the truth at the trigger s_k
  // against the reading of sensing.encoder's encoders at s_k (as a real bench measures
  // its camera)
  ErrorStat theta_vs_encoder_rad, alpha_vs_encoder_m;
};

// Where a run's wall time went, seconds (`twin run --profile`): the plant's stepping,
// the camera's renders, the rest of its image formation (vision/camera/camera_sensor.h:
// ExposureTiming), the estimator, the control updates, the network's deliveries and
// the measurements' sending, the frame sink (overlay and video), the sample sink
// (samples.csv as the run goes) and the rest of the loop.
struct StageProfile {
  double physics_s = 0, render_s = 0, sensor_s = 0, estimator_s = 0, control_s = 0, network_s = 0, video_s = 0,
         outputs_s = 0, loop_s = 0;
};

struct RunResult {
  RunStatus status = RunStatus::kOk;
  double end_time_s = 0;  // when the run stopped (duration, or the failure time)
  double simulated_s = 0;
  double wall_s = 0;
  // the samples in k order, unless the run was asked not to keep them (RunOptions)
  std::vector<SampleRecord> samples;
  std::int64_t sample_count = 0;
  LinkCounters sensor_to_controller, controller_to_actuator;
  // what each link's effects did (network/channel_effects.h); empty without effects
  std::vector<network::EffectCounts> sensor_to_controller_effects, controller_to_actuator_effects;
  std::optional<network::ReplayCounts> replay;  // where the scene has network.sensor_to_controller.replay
  std::optional<KalmanCounts> kalman;          // sensing.velocity: kalman: what the filter fused
  DelayStats tau_sc, tau_ca;                    // ξ_k - s_k and t_k - s_k as realized
  std::int64_t updates_beyond_N1 = 0, updates_without_measurement = 0;
  std::int64_t frames = 0, frames_without_detection = 0;
  std::vector<double> measured_compute_s;  // vision: the estimator's steady-clock times
  network::Trace compute_trace;            // vision: the compute times used, replayable (when kept)
  RunMetrics metrics;
  MeasurementErrors measurement_errors;
  std::vector<std::string> warnings;
  StageProfile profile;
};

// What a frame consumer (video, `twin frame`) sees of one camera frame. With
// ground-truth sensing frames are rendered for it from poses extrapolated over the
// exposure from the state at s_k, so watching never changes the simulation.
struct FrameView {
  std::int64_t k = 0;
  double t_s = 0;
  const cv::Mat* image = nullptr;
  const cv::Mat* y12 = nullptr;  // the sensor's 12-bit codes (RunOptions::frames_y12), else null
  const std::optional<vision::Detection>* detection = nullptr;
  rig::Pose true_pose;  // at s_k
  // the mean of the poses at the exposure's sub-frame instants: the pose at
  // mid-exposure to first order in the motion (what a blurred frame shows)
  rig::Pose mid_exposure_pose;
  Eigen::VectorXd u;  // u_k
  double tau_sc_s = -1, tau_ca_s = -1;
  int d = -1;
};

// What a law throws when it has no u_k to give at s_k (a remote controller that fell
// silent or left, or a stop asked for while waiting for it): the run ends at s_k with
// status controller_lost (interrupted when `stopped`), its samples before k complete.
struct NoCommand {
  std::int64_t k = 0;
  bool stopped = false;
};

// A run at wall-clock pace with its controller outside (`twin serve --pace realtime`):
// each event waits for its instant, the controller hears of each update s_k, and its
// commands come in whenever they arrive (then cross the emulated controller→actuator
// channel). Instants are nanoseconds of the run's own clock, 0 at its start.
class Pacer {
 public:
  virtual ~Pacer() = default;
  struct Command {
    std::int64_t k = 0;
    Tick at_ns = 0;  // when it came
    Eigen::VectorXd u, x_gain;
  };
  // waits until the run's clock reads t_ns: false then; true with `c` when a command
  // comes first. Throws NoCommand when the controller is lost or a stop is asked for.
  virtual bool WaitUntil(Tick t_ns, Command& c) = 0;
  // s_k: the update is due (the controller is told)
  virtual void OnUpdate(std::int64_t k, Tick s_ns) = 0;
  // a command the loop did not take: its sample is settled, or had its command
  virtual void Refused(std::int64_t k) = 0;
};

struct RunOptions {
  std::string controller = "predictor";  // a name of control/controller.h
  // when set, the controller's law instead of the named one's (a Python controller),
  // made from the run's configuration and its design
  using LawFactory = std::function<std::unique_ptr<control::ControllerLaw>(const LoopConfig&, const control::Design&)>;
  LawFactory law;
  // vision: when set, the estimator of every frame instead of the OpenCV one; its wall
  // time is the compute time a `measured` mode reads, as the OpenCV one's is
  vision::ExternalEstimator estimator;
  std::function<void(const FrameView&)> frame_sink;  // may be empty
  // the frame sink also gets each frame's 12-bit codes (FrameView::y12)
  bool frames_y12 = false;
  // Each sample once it is settled (every packet of it delivered or lost), in k order,
  // while the run goes on; may be empty. With keep_samples false the result keeps none
  // (RunResult::samples stays empty) and a run's memory does not grow with its length
  // (but for the measured compute times, 8 bytes a frame, kept for their quantiles).
  std::function<void(const SampleRecord&)> sample_sink;
  // each measurement the controller's receiver accepts, at its arrival ξ_k (the sample's
  // x_measured is what arrived), for a controller outside the twin (`twin serve`)
  std::function<void(const SampleRecord&, Tick arrival_ns)> measurement_sink;
  // when set, the run goes at its pace with the controller it speaks for (the named
  // controller, or law, then only keeps the updates' bookkeeping: d, the (3) count)
  Pacer* pacer = nullptr;
  // vision: each frame's compute time as it is drawn, in k order (compute_times.csv)
  std::function<void(std::int64_t k, const network::TraceEntry&)> compute_sink;
  // false: the result keeps neither the samples nor the compute trace, only the sinks
  // see them
  bool keep_samples = true;
  // called now and then with the fraction done; may be empty
  std::function<void(double)> progress;
  // when set and true, the run stops at its next event with status `interrupted`
  const std::atomic<bool>* stop = nullptr;
  // the renderers that draw the camera's sub-frames, 1 or 2, the second in a process of
  // its own (vision/camera/camera_sensor.h); the frames, and so the results, are the same
  // either way
  int render_threads = 1;
  // time each stage (RunResult::profile, `twin run --profile`); without it the loop reads
  // no clock per event
  bool profile = false;
};

// Every problem of the simulation itself ends in a status; a replayed trace that
// runs out throws network::NetworkError.
RunResult RunClosedLoop(const LoopConfig& config, const RunOptions& options);

}  // namespace twin::engine
