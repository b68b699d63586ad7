#include "network/channel_stats.h"

#include <algorithm>

namespace twin::network {

ChannelStats Summarize(const std::vector<Transmission>& sent, ReceiverPolicy policy,
                       std::vector<std::int64_t>* accepted_k) {
  ChannelStats s;
  s.sent = static_cast<std::int64_t>(sent.size());
  std::vector<const Transmission*> delivered;
  std::vector<Tick> delays;
  for (const Transmission& t : sent) {
    if (t.lost) {
      ++s.lost;
      continue;
    }
    if (t.overtook) ++s.overtaking;
    if (t.held) ++s.held;
    delivered.push_back(&t);
    delays.push_back(t.network_delay_ns);
  }
  std::stable_sort(delivered.begin(), delivered.end(), [](const Transmission* a, const Transmission* b) {
    return a->arrival_ns() != b->arrival_ns() ? a->arrival_ns() < b->arrival_ns() : a->k < b->k;
  });
  Receiver rx(policy);
  for (const Transmission* t : delivered) {
    if (rx.OnArrival(t->k) == Verdict::kAccepted && accepted_k) accepted_k->push_back(t->k);
  }
  s.accepted = rx.accepted();
  s.rejected = rx.rejected();
  if (!delays.empty()) {
    std::sort(delays.begin(), delays.end());
    s.delay_min_s = TicksToSeconds(delays.front());
    s.delay_max_s = TicksToSeconds(delays.back());
    const size_t n = delays.size();
    s.delay_median_s = n % 2 ? TicksToSeconds(delays[n / 2])
                             : 0.5 * (TicksToSeconds(delays[n / 2 - 1]) + TicksToSeconds(delays[n / 2]));
  }
  return s;
}

}  // namespace twin::network
