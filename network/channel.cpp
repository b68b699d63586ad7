#include "network/channel.h"

#include <algorithm>
#include <cmath>

namespace twin::network {

double GilbertElliottConfig::StationaryLossRate() const {
  const double sum = p_good_to_bad + p_bad_to_good;
  const double pi_bad = sum > 0.0 ? p_good_to_bad / sum : 0.0;
  return (1.0 - pi_bad) * loss_good + pi_bad * loss_bad;
}

namespace {
void CheckProbability(double p, const char* name) {
  if (!(p >= 0.0 && p <= 1.0))
    throw NetworkError(std::string(name) + " must lie in [0, 1] (got " + std::to_string(p) + ")");
}
}  // namespace

Channel::Channel(const ChannelConfig& config, std::uint64_t master_seed, const std::string& name)
    : config_(config), name_(name), rng_(master_seed, "network/" + name) {
  CheckProbability(config.loss_probability, "loss_probability");
  if (!(config.scale >= 0.0)) throw NetworkError("the delay scale must be ≥ 0");
  if (config.burst) {
    CheckProbability(config.burst->p_good_to_bad, "p_good_to_bad");
    CheckProbability(config.burst->p_bad_to_good, "p_bad_to_good");
    CheckProbability(config.burst->loss_good, "loss_good");
    CheckProbability(config.burst->loss_bad, "loss_bad");
    if (!(config.burst->congestion_delay_s >= 0.0)) throw NetworkError("congestion_delay_s must be ≥ 0");
  }
  base_ = MakeDelayModel(config.delay);
  if (config.jitter) jitter_ = MakeDelayModel(*config.jitter);
}

DelayBounds Channel::Bounds() const {
  DelayBounds b = base_->Bounds();
  if (jitter_) {
    const DelayBounds j = jitter_->Bounds();
    b.min_s += j.min_s;
    b.max_s += j.max_s;
    b.may_lose = b.may_lose || j.may_lose;
  }
  if (config_.burst) {
    b.max_s += config_.burst->congestion_delay_s;
    b.may_lose = b.may_lose || config_.burst->loss_good > 0 || config_.burst->loss_bad > 0;
  }
  b.may_lose = b.may_lose || config_.loss_probability > 0;
  b.min_s *= config_.scale;
  b.max_s *= config_.scale;
  return b;
}

Transmission Channel::Send(std::int64_t k, Tick send_ns, Tick extra_ns) {
  if (last_k_ && k <= *last_k_) throw NetworkError("packets must be sent in increasing k");
  last_k_ = k;
  Transmission t;
  t.k = k;
  t.send_ns = send_ns;
  t.extra_ns = extra_ns;

  // draws in a fixed order per packet, so each stream is reproducible by seed
  DelayDraw d = base_->Draw(k, rng_);
  if (jitter_) {
    const DelayDraw j = jitter_->Draw(k, rng_);
    d.delay_s += j.delay_s;
    d.lost = d.lost || j.lost;
  }
  if (config_.burst) {
    const double flip = bad_state_ ? config_.burst->p_bad_to_good : config_.burst->p_good_to_bad;
    if (rng_.Bernoulli(flip)) bad_state_ = !bad_state_;
    if (rng_.Bernoulli(bad_state_ ? config_.burst->loss_bad : config_.burst->loss_good)) d.lost = true;
    if (bad_state_) d.delay_s += config_.burst->congestion_delay_s;
  }
  if (config_.loss_probability > 0.0 && rng_.Bernoulli(config_.loss_probability)) d.lost = true;

  t.lost = d.lost;
  t.network_delay_ns = SecondsToTicks(std::max(d.delay_s, 0.0) * config_.scale);
  if (t.lost) return t;

  const Tick raw_arrival = t.arrival_ns();
  if (latest_arrival_ns_ && raw_arrival < *latest_arrival_ns_) {
    // FIFO holds it behind the earlier one (no inversion); otherwise it overtakes
    if (config_.ordering == Ordering::kFifo) {
      t.held = true;
      t.hold_ns = *latest_arrival_ns_ - raw_arrival;
    } else {
      t.overtook = true;
    }
  }
  latest_arrival_ns_ = std::max(latest_arrival_ns_.value_or(raw_arrival), t.arrival_ns());
  return t;
}

void Receiver::Forget(std::int64_t k) {
  if (forgotten_below_ && k <= *forgotten_below_) return;
  forgotten_below_ = k;
  seen_.erase(seen_.begin(), std::lower_bound(seen_.begin(), seen_.end(), k));
}

Verdict Receiver::OnArrival(std::int64_t k) {
  if (forgotten_below_ && k < *forgotten_below_) {
    ++duplicates_;
    return Verdict::kDuplicate;
  }
  const auto it = std::lower_bound(seen_.begin(), seen_.end(), k);
  if (it != seen_.end() && *it == k) {
    ++duplicates_;
    return Verdict::kDuplicate;
  }
  seen_.insert(it, k);
  if (policy_ == ReceiverPolicy::kRejectStale && newest_ && k < *newest_) {
    ++rejected_;
    return Verdict::kRejectedStale;
  }
  newest_ = std::max(newest_.value_or(k), k);
  ++accepted_;
  return Verdict::kAccepted;
}

}  // namespace twin::network
