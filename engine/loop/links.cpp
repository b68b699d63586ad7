// The loop's two links: a packet's sending (the channel's draw, the link's effects)
// and its arrival (the receiver's verdict, the newest measurement, the actuator's input).
#include <algorithm>
#include <cassert>

#include "engine/loop/loop_state.h"

namespace twin::engine {

using core::TicksToSeconds;

namespace {

// packet k is on its channel: kept in k order (where packets leave in k order, at the end)
void SentOn(std::vector<std::int64_t>& in_flight, std::int64_t k) {
  in_flight.insert(std::upper_bound(in_flight.begin(), in_flight.end(), k), k);
}

// the link's effects on a packet entering the network at t_ns: `received` set where
// they change `sent`; true where they drop it
bool Affect(network::ChannelEffects& effects, Tick t_ns, const Eigen::VectorXd& sent, Eigen::VectorXd& received) {
  std::vector<double> values(sent.data(), sent.data() + sent.size());
  if (effects.Apply(TicksToSeconds(t_ns), values)) return true;
  const Eigen::VectorXd out =
      Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  if (out != sent) received = out;
  return false;
}

// packet k is off its channel
void Arrived(std::vector<std::int64_t>& in_flight, std::int64_t k) {
  const auto it = std::lower_bound(in_flight.begin(), in_flight.end(), k);
  assert(it != in_flight.end() && *it == k && "one arrival a packet");
  if (it != in_flight.end() && *it == k) in_flight.erase(it);
}

// a replayed packet (network/effects/replay.h) reaches the receiver, which judges it as
// any other
void OnReplayedArrival(LoopState& loop, std::int64_t slot) {
  const LoopState::ReplayedPacket& p = loop.replayed[static_cast<size_t>(slot)];
  network::ReplayCounts& c = loop.replay_counts;
  ++c.replayed;
  switch (loop.sc_rx.OnArrival(p.k)) {
    case network::Verdict::kAccepted:
      ++c.accepted;
      loop.Accept(p.k, p.x);
      break;
    case network::Verdict::kRejectedStale: ++c.stale; break;
    case network::Verdict::kDuplicate: ++c.duplicates; break;
  }
}

}  // namespace

void LoopState::Accept(std::int64_t k, const Eigen::VectorXd& x) {
  // the newest becomes the previous, and the previous's storage takes the arrival
  std::swap(previous, newest);
  if (!newest) newest.emplace();
  newest->k = k;
  newest->x = x;
  if (kalman) to_fuse.push_back(control::Measurement{k, x});
}

void LoopState::SendMeasurement(SampleRecord& s, Tick sent_ns, Tick sender_delay_ns, bool lost_before) {
  const network::Transmission t = sc.Send(s.k, sent_ns, sender_delay_ns);
  ++result.sensor_to_controller.sent;
  if (!t.lost && !lost_before && !sc_effects.empty())
    lost_before = Affect(sc_effects, sent_ns + sender_delay_ns, s.x_measured, s.x_received);
  const auto& replay = config.network.sensor_to_controller.channel.effects.replay;
  if (replay && !t.lost && !lost_before) lost_before = Replay(*replay, s, TicksToSeconds(sent_ns + sender_delay_ns), t);
  if (t.lost || lost_before) {
    s.sc_lost = true;
    ++result.sensor_to_controller.lost;
    return;
  }
  s.tau_sc_s = TicksToSeconds(t.arrival_ns()) - s.t_s;
  result.sensor_to_controller.overtaking += t.overtook;
  result.sensor_to_controller.held += t.held;
  SentOn(measurements_in_flight, s.k);
  queue.Push(t.arrival_ns(), EventType::kMeasurementArrival, s.k);
}

bool LoopState::Replay(const network::ReplayConfig& r, const SampleRecord& s, double entry_s,
                       const network::Transmission& t) {
  if (r.block_genuine && r.Replaying(entry_s)) {
    ++replay_counts.blocked;
    return true;
  }
  if (!r.Records(entry_s)) return false;
  // the attacker's copy arrives as long after replay_start_s as this one after record_start_s
  replayed.push_back({s.k, s.x_delivered()});
  ++replay_counts.recorded;
  const Tick shift_ns = core::SecondsToTicks(r.replay_start_s - r.record_start_s);
  queue.Push(t.arrival_ns() + shift_ns, EventType::kMeasurementArrival, -static_cast<std::int64_t>(replayed.size()));
  return false;
}

void LoopState::SendCommand(SampleRecord& s, Tick s_ns, Tick sent_ns, Tick sender_delay_ns) {
  const network::Transmission t = ca.Send(s.k, sent_ns, sender_delay_ns);
  LinkCounters& link = result.controller_to_actuator;
  ++link.sent;
  const bool dropped =
      !t.lost && !ca_effects.empty() && Affect(ca_effects, sent_ns + sender_delay_ns, s.u, s.u_received);
  if (t.lost || dropped) {
    s.ca_lost = true;
    ++link.lost;
    return;
  }
  s.tau_ca_s = TicksToSeconds(t.arrival_ns() - s_ns);
  link.overtaking += t.overtook;
  link.held += t.held;
  SentOn(commands_in_flight, s.k);
  queue.Push(t.arrival_ns(), EventType::kCommandArrival, s.k);
}

// ξ_k: x(s_k) reaches the controller's receiver
void OnMeasurementArrival(LoopState& loop, const Event& e) {
  if (e.index < 0) return OnReplayedArrival(loop, -e.index - 1);
  SampleRecord& s = loop.Record(e.index);
  if (loop.sc_rx.OnArrival(e.index) == network::Verdict::kAccepted) {
    ++loop.result.sensor_to_controller.accepted;
    if (loop.options.measurement_sink) loop.options.measurement_sink(s, e.time_ns);
    loop.Accept(e.index, s.x_delivered());
  } else {
    ++loop.result.sensor_to_controller.rejected;
    s.sc_rejected = true;
  }
  Arrived(loop.measurements_in_flight, e.index);
}

// t_k: u_k reaches the actuator, which applies it unless it is stale
void OnCommandArrival(LoopState& loop, const Event& e) {
  SampleRecord& s = loop.Record(e.index);
  if (loop.ca_rx.OnArrival(e.index) == network::Verdict::kAccepted) {
    ++loop.result.controller_to_actuator.accepted;
    loop.plant->SetInput(s.u_delivered());
  } else {
    ++loop.result.controller_to_actuator.rejected;
    s.ca_rejected = true;
  }
  Arrived(loop.commands_in_flight, e.index);
}

}  // namespace twin::engine
