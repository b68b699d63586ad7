// One direction of the network: sensor→controller or controller→actuator.
//
// Send(k, t_send, extra) draws packet k's network delay from the composed model
//   delay = base(k) + jitter(k) + (Markov bad state ? congestion_delay : 0)
// and loses it with the configured probability or the Markov state's loss rate. The
// arrival time is t_send + extra + delay, where `extra` is a delay the sender adds
// (the measured vision time, for example). Timing contract: the packet exists for
// the receiver from its arrival time on; nothing arrives before it is sent.
//
// Ordering: `kAsSent` lets packets overtake each other (the receiver then rejects
// stale ones, Fig. 2); `kFifo` holds a packet until every earlier one has arrived,
// which enforces Assumption 2 (t_k strictly increasing). The first counts the packets
// that overtook an earlier one (inversions), the second those it held.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/tick.h"
#include "network/channel_effects.h"
#include "network/delay_models.h"

namespace twin::network {

// The receiving end's policy for packets that arrive out of order.
enum class ReceiverPolicy { kRejectStale, kAcceptAll };

// Two-state Markov (Gilbert–Elliott) model of congestion bursts, stepped once per packet.
struct GilbertElliottConfig {
  double p_good_to_bad = 0.0;
  double p_bad_to_good = 1.0;
  double loss_good = 0.0;
  double loss_bad = 0.0;
  double congestion_delay_s = 0.0;  // added in the bad state
  // long-run loss rate π_G loss_good + π_B loss_bad, π_B = p_gb / (p_gb + p_bg)
  double StationaryLossRate() const;

  template <class V>
  void Fields(V& v) {
    v.Required("p_good_to_bad", p_good_to_bad, core::Probability(), "per-packet probability of entering the bad state");
    v.Required("p_bad_to_good", p_bad_to_good, core::Probability(), "per-packet probability of leaving it");
    v.Field("loss_good", loss_good, core::Probability(), "loss probability in the good state");
    v.Field("loss_bad", loss_bad, core::Probability(), "loss probability in the bad state");
    v.Field("congestion_delay_s", congestion_delay_s, core::NonNegative(), "delay added in the bad state, s");
  }
};

enum class Ordering { kAsSent, kFifo };

struct ChannelConfig {
  DelayModelConfig delay;
  std::optional<DelayModelConfig> jitter;  // added to the base delay
  double loss_probability = 0.0;
  std::optional<GilbertElliottConfig> burst;
  Ordering ordering = Ordering::kAsSent;
  ChannelEffectsConfig effects;  // quantizer, jamming, deception (channel_effects.h)
  double scale = 1.0;  // multiplies every drawn delay (delay sweeps); not a scene key

  // the keys every link shares
  template <class V>
  void Fields(V& v) {
    v.Field("delay", delay, "the network delay per packet (a delay model)");
    v.Field("jitter", jitter, "a second delay model added to it");
    v.Field("loss_probability", loss_probability, core::Probability(), "Bernoulli loss per packet");
    v.Field("burst", burst, "Gilbert–Elliott congestion bursts");
    effects.Fields(v);
  }
  // names replayed traces' channel (default `name`); a replay holds jitter and loss itself
  std::optional<core::Problem> Load(const std::string& name) {
    if (std::holds_alternative<ReplayDelay>(delay) && (jitter || loss_probability > 0 || burst)) {
      return core::Problem{
          "", "a replayed delay already holds jitter and loss: leave out jitter, loss_probability and burst"};
    }
    NameReplay(delay, name);
    if (jitter) NameReplay(*jitter, name);
    return std::nullopt;
  }
};

// The sensor→controller link: the channel and the controller's receiver.
struct SensorLinkConfig {
  static constexpr const char* kName = "sensor_to_controller";
  ChannelConfig channel;
  ReceiverPolicy receiver = ReceiverPolicy::kRejectStale;

  template <class V>
  void Fields(V& v) {
    channel.Fields(v);
    v.Enum("receiver", receiver,
           {{ReceiverPolicy::kRejectStale, "reject_stale"}, {ReceiverPolicy::kAcceptAll, "accept_all"}},
           "reject_stale drops a measurement older than the newest accepted one (Fig. 2); with "
           "accept_all the controller acts on the one accepted last, older or not");
  }
  std::optional<core::Problem> Validate() { return channel.Load(kName); }
};

// The controller→actuator link: reject_stale lets commands overtake and drops stale
// ones; fifo holds each until the earlier ones have arrived (Assumption 2).
struct ActuatorLinkConfig {
  static constexpr const char* kName = "controller_to_actuator";
  ChannelConfig channel;

  ReceiverPolicy receiver() const {
    return channel.ordering == Ordering::kFifo ? ReceiverPolicy::kAcceptAll : ReceiverPolicy::kRejectStale;
  }
  template <class V>
  void Fields(V& v) {
    channel.Fields(v);
    v.Enum("ordering", channel.ordering, {{Ordering::kAsSent, "reject_stale"}, {Ordering::kFifo, "fifo"}},
           "reject_stale: commands may overtake, stale ones are dropped; fifo: held in order (Assumption 2)");
  }
  std::optional<core::Problem> Validate() { return channel.Load(kName); }
};

struct NetworkConfig {
  SensorLinkConfig sensor_to_controller;
  ActuatorLinkConfig controller_to_actuator;

  template <class V>
  void Fields(V& v) {
    v.Field(SensorLinkConfig::kName, sensor_to_controller, "measurements from the camera or sensor");
    v.Field(ActuatorLinkConfig::kName, controller_to_actuator, "commands to the servo drive");
  }
};

struct Transmission {
  std::int64_t k = 0;
  Tick send_ns = 0;
  Tick extra_ns = 0;          // sender-supplied delay before transmission
  Tick network_delay_ns = 0;  // drawn delay (before FIFO holding)
  Tick hold_ns = 0;           // FIFO holding
  bool lost = false;
  bool overtook = false;  // arrived before an earlier-sent packet (an inversion)
  bool held = false;      // FIFO: held back so as not to overtake one
  Tick arrival_ns() const { return send_ns + extra_ns + network_delay_ns + hold_ns; }
  // what was drawn, as the trace row the replay model reproduces exactly
  TraceEntry drawn() const { return TraceEntry{lost, network_delay_ns}; }
};

class Channel {
 public:
  // Throws NetworkError for invalid parameters. The random stream is derived from
  // `master_seed` by `name`.
  Channel(const ChannelConfig& config, std::uint64_t master_seed, const std::string& name);

  // Packets must be sent in increasing k.
  Transmission Send(std::int64_t k, Tick send_ns, Tick extra_ns = 0);

  // bounds of the network delay (extra delays not included)
  DelayBounds Bounds() const;
  const std::string& name() const { return name_; }

 private:
  ChannelConfig config_;
  std::string name_;
  Rng rng_;
  std::unique_ptr<DelayModel> base_, jitter_;
  bool bad_state_ = false;
  std::optional<Tick> latest_arrival_ns_;
  std::optional<std::int64_t> last_k_;
};

enum class Verdict { kAccepted, kRejectedStale, kDuplicate };

// Called at each arrival, in arrival order. kRejectStale is the paper's message
// rejection: a packet older than the newest accepted one is discarded (Fig. 2).
// A packet seen before is a duplicate under either policy. The packets seen are
// remembered until Forget(k) says that no packet below k will arrive any more.
class Receiver {
 public:
  explicit Receiver(ReceiverPolicy policy) : policy_(policy) {}
  Verdict OnArrival(std::int64_t k);
  // every packet below `k` has arrived or is lost: an arrival below it is a duplicate
  void Forget(std::int64_t k);
  std::optional<std::int64_t> newest() const { return newest_; }
  ReceiverPolicy policy() const { return policy_; }
  std::int64_t accepted() const { return accepted_; }
  std::int64_t rejected() const { return rejected_; }
  std::int64_t duplicates() const { return duplicates_; }

 private:
  ReceiverPolicy policy_;
  std::optional<std::int64_t> newest_;
  std::vector<std::int64_t> seen_;  // sorted, at or above forgotten_below_
  std::optional<std::int64_t> forgotten_below_;
  std::int64_t accepted_ = 0, rejected_ = 0, duplicates_ = 0;
};

}  // namespace twin::network
