// What the closed loop's event handlers share (closed_loop.cpp): the plant, the
// controller, both channels with their receivers, the event queue, the packets in
// flight, the newest accepted measurement and the run's records. Internal to the
// loop layer; the sensing strategies (sensing.h) act on it.
#pragma once

#include <cassert>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "control/controller.h"
#include "engine/loop/closed_loop.h"
#include "engine/loop/event_queue.h"
#include "engine/loop/kalman_velocity.h"
#include "engine/loop/metrics.h"
#include "engine/loop/vision_pipeline.h"
#include "network/channel.h"

namespace twin::engine {

class Sensing;

struct LoopState {
  LoopState(const LoopConfig& config, const RunOptions& options);
  ~LoopState();

  const LoopConfig& config;
  const RunOptions& options;
  const Tick period_ns, end_ns;
  // a delay sweep scales all of τsc: the sender's delays (processing, camera
  // latency, compute time) as well as the network's
  const double sc_scale;
  std::unique_ptr<Plant> plant;
  control::SampledController controller;
  network::Channel sc, ca;
  network::Receiver sc_rx, ca_rx;
  network::ChannelEffects sc_effects, ca_effects;
  // network.sensor_to_controller.replay: the packets the attacker recorded (event index
  // −1 − slot) and what the attack did
  struct ReplayedPacket {
    std::int64_t k = 0;
    Eigen::VectorXd x;
  };
  std::vector<ReplayedPacket> replayed;
  network::ReplayCounts replay_counts;
  EventQueue queue;
  // the samples whose measurement or command is on its channel, in k order (packets
  // leave in k order); what a packet carries is its record's x_measured or u, which
  // stays open until the packet has arrived or is lost
  std::vector<std::int64_t> measurements_in_flight, commands_in_flight;
  // the newest accepted measurement, and the one before it: a measurement that
  // arrives at its own sampling instant (τsc = 0) is used from the next update on
  std::optional<control::Measurement> newest, previous;
  // sensing.velocity: kalman: the controller's filter, the accepted measurements it has
  // not fused yet (in arrival order) and its estimate of the newest fused
  std::optional<KalmanVelocity> kalman;
  std::vector<control::Measurement> to_fuse;
  std::optional<control::Measurement> filtered;
  // the control update a stepped loop (SteppedLoop) paused at
  std::optional<Event> paused;
  RunResult result;
  std::unique_ptr<Sensing> sensing;
  mutable double video_s = 0;  // in the frame sink

  // the samples not yet settled, from first_open_k on: a packet of theirs is in flight,
  // the camera is still exposing their frame, or their control update is to come
  std::deque<SampleRecord> open;
  std::int64_t first_open_k = 0;
  MetricsAccumulator metrics{config.sensing.encoder};
  SampleRecord& Record(std::int64_t k) {
    assert(k >= first_open_k && "a settled sample is not changed again");
    return open[static_cast<size_t>(k - first_open_k)];
  }
  // hands the settled samples (all of them with `all`) to the metrics, the sample sink
  // and, when kept, the result; the receivers forget the settled indices
  void Settle(bool all);
  // vision: frame k's compute time, to the compute sink and, when kept, the result
  void RecordCompute(std::int64_t k, const network::TraceEntry& e);
  // the receiver accepted x(s_k): the newest measurement, and one for the filter
  void Accept(std::int64_t k, const Eigen::VectorXd& x);
  // the sensor's packet for sample s: on the channel at sent_ns with the sender's delay
  void SendMeasurement(SampleRecord& s, Tick sent_ns, Tick sender_delay_ns, bool lost_before);
  // u_k on the controller→actuator channel at sent_ns (≥ s_k = s_ns) with the sender's delay
  void SendCommand(SampleRecord& s, Tick s_ns, Tick sent_ns, Tick sender_delay_ns);
  // the replay attack on the packet entering the network at entry_s: recorded (and its
  // copy scheduled), or dropped (true) while the replay replaces the stream
  bool Replay(const network::ReplayConfig& r, const SampleRecord& s, double entry_s, const network::Transmission& t);
  // hands a frame to the frame sink, one per sampling period of the run (none at
  // the end instant itself, none before the sample's control update)
  void EmitFrame(const SampleRecord& s, const CapturedFrame& frame, const rig::Pose& true_pose,
                 const rig::Pose& mid_exposure_pose) const;
};

// The phases of a run (closed_loop.cpp), which RunClosedLoop and the stepped loop
// (stepped_loop.h) share:
// the delay-bound warnings, and the first sample's events, the end's and the impulses'
void Start(LoopState& loop);
enum class Ran { kEnded, kStopped, kPaused, kControllerLost };
// pops events until the end, until the plant leaves its valid range, until stopped or,
// with `pause`, until a control update is due (which loop.paused then holds)
Ran RunEvents(LoopState& loop, bool pause);
// s_k: u_k from the newest accepted measurement, sent to the actuator
void OnControl(LoopState& loop, const Event& e);
// ξ_k: x(s_k) reaches the controller's receiver; t_k: u_k reaches the actuator, which
// applies it unless it is stale (links.cpp)
void OnMeasurementArrival(LoopState& loop, const Event& e);
void OnCommandArrival(LoopState& loop, const Event& e);
// paced (closed_loop.h: Pacer, paced.cpp): the update, which only tells the controller;
// a command as it comes (false when its sample has one or was given up)
void OnPacedControl(LoopState& loop, const Event& e, const std::optional<control::Measurement>& usable);
bool OnCommandReceived(LoopState& loop, const Pacer::Command& c);
// the profile's split, the status (the plant's, unless the run was stopped or lost its
// controller), the last samples settled, the metrics
void End(LoopState& loop, Ran ran);

}  // namespace twin::engine
