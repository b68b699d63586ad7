// Summary of one channel over a run: delays of delivered packets, reordering,
// rejection and loss rates (all rates are per packet sent), computed in memory that
// does not grow with the number of packets.
//
// LinkSummary takes the transmissions in send order and delivers them to a Receiver
// in arrival order (ties by k). A packet sent at s cannot arrive before s, so every
// packet in flight that arrives at or before the next send time is delivered then:
// only the packets in flight are kept (as many as the delay spans sampling periods).
//
// The median delay is exact, in two passes over the same delays: the first counts
// them in log-linear buckets (exact below 4096 ns, then 4096 buckets per octave:
// 1.7 MB, whatever the count); the second keeps only the delays in the buckets that
// hold the middle ranks. A channel is a pure function of its seed, so the second pass
// re-sends the same packets through a second Channel.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <utility>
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

// The exact median of a stream of non-negative ticks seen twice (see above).
class TwoPassMedian {
 public:
  TwoPassMedian();
  void Count(Tick v);    // first pass
  void Collect(Tick v);  // second pass, the same values in any order
  std::int64_t count() const { return n_; }
  // the median after both passes, s (mean of the two middle values for an even count)
  double MedianSeconds() const;

 private:
  static std::size_t Bucket(Tick v);
  std::size_t BucketOfRank(std::int64_t rank, std::int64_t* before) const;
  std::vector<std::int64_t> buckets_;
  std::int64_t n_ = 0;
  bool located_ = false;
  std::size_t lo_bucket_ = 0, hi_bucket_ = 0;
  std::int64_t lo_before_ = 0, hi_before_ = 0;  // values in lower buckets
  std::map<Tick, std::int64_t> lo_values_, hi_values_;
  void Locate();
};

class LinkSummary {
 public:
  // `on_accepted` is called with each accepted k, in arrival order
  explicit LinkSummary(ReceiverPolicy policy, std::function<void(std::int64_t)> on_accepted = {});
  // transmissions in send order (k and send time increasing)
  void Add(const Transmission& t);
  // delivers what is still in flight; the median needs the second pass
  ChannelStats Finish();
  TwoPassMedian& median() { return median_; }
  std::size_t in_flight() const { return in_flight_.size(); }

 private:
  void DeliverUntil(Tick t_ns);
  ChannelStats s_;
  Receiver rx_;
  std::function<void(std::int64_t)> on_accepted_;
  std::set<std::pair<Tick, std::int64_t>> in_flight_;  // (arrival, k)
  std::set<std::int64_t> in_flight_k_;
  std::int64_t next_k_ = 0;
  bool any_delivered_ = false;
  Tick min_delay_ = 0, max_delay_ = 0;
  TwoPassMedian median_;
};

// Both passes over transmissions held in memory (small runs and tests); returns the
// accepted k in arrival order through `accepted_k` when given.
ChannelStats Summarize(const std::vector<Transmission>& sent, ReceiverPolicy policy,
                       std::vector<std::int64_t>* accepted_k = nullptr);

}  // namespace twin::network
