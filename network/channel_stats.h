// Summary of one channel over a run: delays of delivered packets, reordering,
// rejection and loss rates (all rates are per packet sent).
#pragma once

#include <cstdint>
#include <vector>

#include "network/channel.h"

namespace twin::network {

struct ChannelStats {
  std::int64_t sent = 0;
  std::int64_t lost = 0;
  std::int64_t overtaking = 0;  // arrived before an earlier-sent packet
  std::int64_t held = 0;        // FIFO: held back behind an earlier-sent packet
  std::int64_t rejected = 0;    // stale under the receiver policy
  std::int64_t accepted = 0;
  double delay_min_s = 0, delay_median_s = 0, delay_max_s = 0;  // network delay of delivered packets
  double loss_rate() const { return sent ? static_cast<double>(lost) / sent : 0.0; }
  double reorder_rate() const { return sent ? static_cast<double>(overtaking) / sent : 0.0; }
  double rejection_rate() const { return sent ? static_cast<double>(rejected) / sent : 0.0; }
};

// Delivers `sent` in arrival order (ties by k) to a Receiver with `policy`, and
// returns the accepted k in arrival order through `accepted_k` when given.
ChannelStats Summarize(const std::vector<Transmission>& sent, ReceiverPolicy policy,
                       std::vector<std::int64_t>* accepted_k = nullptr);

}  // namespace twin::network
