#include "network/channel_stats.h"

#include <limits>

namespace twin::network {
namespace {
constexpr int kMantissaBits = 12;
constexpr Tick kExact = Tick{1} << kMantissaBits;  // below this each value has its bucket
constexpr int kOctaves = 63 - kMantissaBits;
}  // namespace

TwoPassMedian::TwoPassMedian() : buckets_(static_cast<std::size_t>(kExact) * (1 + kOctaves), 0) {}

std::size_t TwoPassMedian::Bucket(Tick v) {
  if (v < kExact) return static_cast<std::size_t>(std::max<Tick>(v, 0));
  const auto u = static_cast<std::uint64_t>(v);
  const int e = 63 - __builtin_clzll(u);  // ≥ kMantissaBits
  const std::uint64_t mantissa = (u >> (e - kMantissaBits)) & (kExact - 1);
  return static_cast<std::size_t>(kExact) * static_cast<std::size_t>(1 + e - kMantissaBits) + mantissa;
}

void TwoPassMedian::Count(Tick v) {
  ++buckets_[Bucket(v)];
  ++n_;
}

std::size_t TwoPassMedian::BucketOfRank(std::int64_t rank, std::int64_t* before) const {
  std::int64_t seen = 0;
  for (std::size_t b = 0; b < buckets_.size(); ++b) {
    if (seen + buckets_[b] > rank) {
      *before = seen;
      return b;
    }
    seen += buckets_[b];
  }
  *before = seen;
  return buckets_.size() - 1;
}

void TwoPassMedian::Locate() {
  lo_bucket_ = BucketOfRank((n_ - 1) / 2, &lo_before_);
  hi_bucket_ = BucketOfRank(n_ / 2, &hi_before_);
  located_ = true;
}

void TwoPassMedian::Collect(Tick v) {
  if (n_ == 0) return;
  if (!located_) Locate();
  const std::size_t b = Bucket(v);
  if (b == lo_bucket_) ++lo_values_[v];
  if (b == hi_bucket_) ++hi_values_[v];
}

namespace {
Tick ValueOfRank(const std::map<Tick, std::int64_t>& values, std::int64_t rank_in_bucket) {
  for (const auto& [v, c] : values) {
    if (rank_in_bucket < c) return v;
    rank_in_bucket -= c;
  }
  throw NetworkError("the median's second pass saw other values than the first");
}
}  // namespace

double TwoPassMedian::MedianSeconds() const {
  if (n_ == 0) return 0.0;
  const Tick lo = ValueOfRank(lo_values_, (n_ - 1) / 2 - lo_before_);
  const Tick hi = ValueOfRank(hi_values_, n_ / 2 - hi_before_);
  return lo == hi ? TicksToSeconds(lo) : 0.5 * (TicksToSeconds(lo) + TicksToSeconds(hi));
}

LinkSummary::LinkSummary(ReceiverPolicy policy, std::function<void(std::int64_t)> on_accepted)
    : rx_(policy), on_accepted_(std::move(on_accepted)) {}

void LinkSummary::DeliverUntil(Tick t_ns) {
  while (!in_flight_.empty() && in_flight_.begin()->first <= t_ns) {
    const std::int64_t k = in_flight_.begin()->second;
    in_flight_.erase(in_flight_.begin());
    in_flight_k_.erase(k);
    if (rx_.OnArrival(k) == Verdict::kAccepted && on_accepted_) on_accepted_(k);
  }
  // every packet below the oldest in flight has arrived or was lost
  rx_.Forget(in_flight_k_.empty() ? next_k_ : *in_flight_k_.begin());
}

void LinkSummary::Add(const Transmission& t) {
  DeliverUntil(t.send_ns);
  ++s_.sent;
  next_k_ = t.k + 1;
  if (t.lost) {
    ++s_.lost;
    return;
  }
  if (t.overtook) ++s_.overtaking;
  if (t.held) ++s_.held;
  min_delay_ = any_delivered_ ? std::min(min_delay_, t.network_delay_ns) : t.network_delay_ns;
  max_delay_ = any_delivered_ ? std::max(max_delay_, t.network_delay_ns) : t.network_delay_ns;
  any_delivered_ = true;
  median_.Count(t.network_delay_ns);
  in_flight_.emplace(t.arrival_ns(), t.k);
  in_flight_k_.insert(t.k);
}

ChannelStats LinkSummary::Finish() {
  DeliverUntil(std::numeric_limits<Tick>::max());
  s_.accepted = rx_.accepted();
  s_.rejected = rx_.rejected();
  if (any_delivered_) {
    s_.delay_min_s = TicksToSeconds(min_delay_);
    s_.delay_max_s = TicksToSeconds(max_delay_);
  }
  return s_;
}

ChannelStats Summarize(const std::vector<Transmission>& sent, ReceiverPolicy policy,
                       std::vector<std::int64_t>* accepted_k) {
  LinkSummary summary(policy, [accepted_k](std::int64_t k) {
    if (accepted_k) accepted_k->push_back(k);
  });
  for (const Transmission& t : sent) summary.Add(t);
  ChannelStats s = summary.Finish();
  for (const Transmission& t : sent) {
    if (!t.lost) summary.median().Collect(t.network_delay_ns);
  }
  s.delay_median_s = summary.median().MedianSeconds();
  return s;
}

}  // namespace twin::network
