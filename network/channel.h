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
// which enforces Assumption 2 (t_k strictly increasing). Both count the packets that
// would have overtaken an earlier one.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "network/delay_model.h"
#include "engine/core/tick.h"

namespace twin::network {

// Two-state Markov (Gilbert–Elliott) model of congestion bursts, stepped once per packet.
struct GilbertElliottConfig {
  bool enabled = false;
  double p_good_to_bad = 0.0;
  double p_bad_to_good = 1.0;
  double loss_good = 0.0;
  double loss_bad = 0.0;
  double congestion_delay_s = 0.0;  // added in the bad state
  // long-run loss rate π_G loss_good + π_B loss_bad, π_B = p_gb / (p_gb + p_bg)
  double StationaryLossRate() const;
};

enum class Ordering { kAsSent, kFifo };

struct ChannelConfig {
  DelayModelConfig delay;
  std::optional<DelayModelConfig> jitter;  // added to the base delay
  double loss_probability = 0.0;
  GilbertElliottConfig burst;
  Ordering ordering = Ordering::kAsSent;
  double scale = 1.0;  // multiplies every drawn delay (delay sweeps)
};

struct Transmission {
  std::int64_t k = 0;
  Tick send_ns = 0;
  Tick extra_ns = 0;          // sender-supplied delay before transmission
  Tick network_delay_ns = 0;  // drawn delay (before FIFO holding)
  Tick hold_ns = 0;           // FIFO holding
  bool lost = false;
  bool overtook = false;  // arrived (or would have) before an earlier-sent packet
  Tick arrival_ns() const { return send_ns + extra_ns + network_delay_ns + hold_ns; }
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
  // what was drawn, as a trace the replay model reproduces exactly
  const Trace& realized() const { return realized_; }

 private:
  ChannelConfig config_;
  std::string name_;
  Rng rng_;
  std::unique_ptr<DelayModel> base_, jitter_;
  bool bad_state_ = false;
  std::optional<Tick> latest_arrival_ns_;
  std::optional<std::int64_t> last_k_;
  Trace realized_;
};

// The receiving end's policy for packets that arrive out of order.
enum class ReceiverPolicy { kRejectStale, kAcceptAll };

enum class Verdict { kAccepted, kRejectedStale, kDuplicate };

// Called at each arrival, in arrival order. kRejectStale is the paper's message
// rejection: a packet older than the newest accepted one is discarded (Fig. 2).
// A packet seen before is a duplicate under either policy.
class Receiver {
 public:
  explicit Receiver(ReceiverPolicy policy) : policy_(policy) {}
  Verdict OnArrival(std::int64_t k);
  std::optional<std::int64_t> newest() const { return newest_; }
  std::int64_t accepted() const { return accepted_; }
  std::int64_t rejected() const { return rejected_; }
  std::int64_t duplicates() const { return duplicates_; }

 private:
  ReceiverPolicy policy_;
  std::optional<std::int64_t> newest_;
  std::vector<std::int64_t> seen_;  // sorted, for accept-all duplicate checks
  std::int64_t accepted_ = 0, rejected_ = 0, duplicates_ = 0;
};

}  // namespace twin::network
