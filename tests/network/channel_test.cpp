#include "network/channel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <limits>
#include <filesystem>
#include <fstream>

#include "network/channel_stats.h"
#include "network/trace_io.h"

namespace twin::network {
namespace {

ChannelConfig Pattern85() {
  ChannelConfig c;
  c.delay = PatternDelay{{0.5, 2.0, 1.0, 0.7}};
  return c;
}

std::vector<Transmission> SendAll(Channel& ch, int samples, double period_s) {
  std::vector<Transmission> out;
  for (int k = 0; k < samples; ++k) out.push_back(ch.Send(k, SecondsToTicks(k * period_s)));
  return out;
}

TEST(Channel, Pattern85RejectsExactlyTheMeasurements4mPlus1) {
  Channel ch(Pattern85(), 1, "sc");
  const auto sent = SendAll(ch, 40, 0.8);
  std::vector<std::int64_t> accepted;
  const ChannelStats s = Summarize(sent, ReceiverPolicy::kRejectStale, &accepted);
  EXPECT_EQ(s.rejected, 10);
  for (int k = 0; k < 40; ++k) {
    const bool kept = std::find(accepted.begin(), accepted.end(), k) != accepted.end();
    EXPECT_EQ(kept, k % 4 != 1) << "k = " << k;
  }
  // accept-all keeps every packet
  EXPECT_EQ(Summarize(sent, ReceiverPolicy::kAcceptAll).rejected, 0);
}

TEST(Channel, FifoHoldsOvertakersAndKeepsArrivalsIncreasing) {
  ChannelConfig c = Pattern85();
  c.ordering = Ordering::kFifo;
  Channel ch(c, 1, "ca");
  const auto sent = SendAll(ch, 20, 0.8);
  int held = 0;
  for (size_t k = 1; k < sent.size(); ++k) {
    EXPECT_GE(sent[k].arrival_ns(), sent[k - 1].arrival_ns());
    held += sent[k].hold_ns > 0;
  }
  EXPECT_EQ(held, 5);  // x(s_{4m+2}) waits for x(s_{4m+1})
  // held packets are counted as held, not as overtaking: deliveries have no inversion
  const ChannelStats stats = Summarize(sent, ReceiverPolicy::kAcceptAll);
  EXPECT_EQ(stats.overtaking, 0);
  EXPECT_EQ(stats.held, 5);
}

TEST(Channel, SaturatedDelaysNeverArriveWithinARun) {
  ChannelConfig c;
  c.delay = ConstantDelay{1e10};  // beyond what a Tick holds as nanoseconds
  Channel ch(c, 1, "ca");
  const Transmission t = ch.Send(0, 0);
  EXPECT_GT(t.arrival_ns(), core::SecondsToTicks(1e9));  // after the longest run
  EXPECT_EQ(core::SecondsToTicks(1e300), core::kMaxTicks);
  EXPECT_EQ(core::SecondsToTicks(std::numeric_limits<double>::infinity()), core::kMaxTicks);
  EXPECT_EQ(core::SecondsToTicks(-1e300), -core::kMaxTicks);
}

TEST(Channel, SameSeedSameTraceOtherSeedOtherTrace) {
  ChannelConfig c;
  c.delay = UniformDelay{0.001, 0.02};
  c.loss_probability = 0.1;
  Channel a(c, 42, "sc"), b(c, 42, "sc"), other(c, 43, "sc"), other_name(c, 42, "ca");
  auto same = [](const std::vector<Transmission>& x, const std::vector<Transmission>& y) {
    if (x.size() != y.size()) return false;
    for (size_t i = 0; i < x.size(); ++i) {
      if (x[i].lost != y[i].lost || x[i].network_delay_ns != y[i].network_delay_ns) return false;
    }
    return true;
  };
  const auto from_a = SendAll(a, 500, 0.02);
  EXPECT_TRUE(same(from_a, SendAll(b, 500, 0.02)));
  EXPECT_FALSE(same(from_a, SendAll(other, 500, 0.02)));
  EXPECT_FALSE(same(from_a, SendAll(other_name, 500, 0.02)));
}

TEST(Channel, WrittenTraceReplaysToIdenticalDeliveries) {
  ChannelConfig c;
  c.delay = LogNormalDelay{0.01, 0.008, 0.0, std::nullopt};
  c.burst = GilbertElliottConfig{0.05, 0.3, 0.0, 0.5, 0.004};
  Channel original(c, 9, "sc");
  const auto sent = SendAll(original, 2000, 0.02);

  const auto path = std::filesystem::temp_directory_path() / "twin-replay-test.csv";
  {
    std::ofstream out(path);
    TraceCsvWriter writer(out);
    for (const Transmission& t : sent) writer.Row("sc", t.k, t.drawn());
  }
  ChannelConfig replay;
  ReplayDelay r;
  r.trace = std::make_shared<Trace>(ReadTraceCsv(path.string(), "sc"));
  replay.delay = r;
  std::filesystem::remove(path);
  Channel replayed(replay, 12345, "sc");
  const auto again = SendAll(replayed, 2000, 0.02);
  int lost = 0;
  for (size_t k = 0; k < sent.size(); ++k) {
    ASSERT_EQ(sent[k].lost, again[k].lost) << k;
    lost += sent[k].lost;
    if (!sent[k].lost) {
      ASSERT_EQ(sent[k].arrival_ns(), again[k].arrival_ns()) << k;
    }
  }
  EXPECT_GT(lost, 0);
  EXPECT_THROW(replayed.Send(2000, 0), NetworkError);  // beyond the trace
}

TEST(Channel, GilbertElliottLongRunLossMatchesClosedForm) {
  ChannelConfig c;
  c.burst = GilbertElliottConfig{0.02, 0.25, 0.01, 0.6, 0.0};
  Channel ch(c, 5, "sc");
  const int n = 200000;
  int lost = 0;
  for (int k = 0; k < n; ++k) lost += ch.Send(k, k).lost;
  const double expected = c.burst->StationaryLossRate();  // 0.0537...
  // bursts correlate the losses: allow a generous 8% relative error at this length
  EXPECT_NEAR(static_cast<double>(lost) / n, expected, 0.08 * expected);
}

TEST(Channel, BadParametersAreErrors) {
  ChannelConfig neg;
  neg.delay = ConstantDelay{-0.1};
  EXPECT_THROW(Channel(neg, 1, "x"), NetworkError);
  ChannelConfig inverted;
  inverted.delay = UniformDelay{0.02, 0.01};
  EXPECT_THROW(Channel(inverted, 1, "x"), NetworkError);
  ChannelConfig loss;
  loss.loss_probability = 1.5;
  EXPECT_THROW(Channel(loss, 1, "x"), NetworkError);
  ChannelConfig burst;
  burst.burst = GilbertElliottConfig{-0.1, 0.5, 0, 0, 0};
  EXPECT_THROW(Channel(burst, 1, "x"), NetworkError);
}

TEST(Receiver, DuplicatesAreIgnoredAndCounted) {
  Receiver rx(ReceiverPolicy::kRejectStale);
  EXPECT_EQ(rx.OnArrival(0), Verdict::kAccepted);
  EXPECT_EQ(rx.OnArrival(2), Verdict::kAccepted);
  EXPECT_EQ(rx.OnArrival(1), Verdict::kRejectedStale);
  EXPECT_EQ(rx.OnArrival(2), Verdict::kDuplicate);
  EXPECT_EQ(rx.OnArrival(3), Verdict::kAccepted);
  EXPECT_EQ(rx.accepted(), 3);
  EXPECT_EQ(rx.rejected(), 1);
  EXPECT_EQ(rx.duplicates(), 1);
  Receiver all(ReceiverPolicy::kAcceptAll);
  all.OnArrival(2);
  EXPECT_EQ(all.OnArrival(1), Verdict::kAccepted);
  EXPECT_EQ(all.OnArrival(1), Verdict::kDuplicate);
}

TEST(Receiver, ForgottenPacketsAreDuplicates) {
  Receiver rx(ReceiverPolicy::kAcceptAll);
  EXPECT_EQ(rx.OnArrival(1), Verdict::kAccepted);
  EXPECT_EQ(rx.OnArrival(0), Verdict::kAccepted);
  rx.Forget(2);
  EXPECT_EQ(rx.OnArrival(1), Verdict::kDuplicate);
  EXPECT_EQ(rx.OnArrival(3), Verdict::kAccepted);
  EXPECT_EQ(rx.OnArrival(2), Verdict::kAccepted);
  EXPECT_EQ(rx.duplicates(), 1);
}

// the exact median by sorting, as an independent reference
double SortedMedianS(std::vector<Tick> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? TicksToSeconds(v[n / 2]) : 0.5 * (TicksToSeconds(v[n / 2 - 1]) + TicksToSeconds(v[n / 2]));
}

TEST(TwoPassMedian, EqualsTheSortedMedian) {
  std::mt19937_64 gen(7);
  std::lognormal_distribution<double> wide(std::log(5e6), 1.5);  // ns, spanning many octaves
  for (int n : {1, 2, 3, 10, 1001, 20000}) {
    for (int kind = 0; kind < 4; ++kind) {
      std::vector<Tick> v;
      for (int i = 0; i < n; ++i) {
        switch (kind) {
          case 0: v.push_back(static_cast<Tick>(wide(gen))); break;
          case 1: v.push_back(Tick{4'000'000} + static_cast<Tick>(gen() % 3)); break;  // a spike in one bucket
          case 2: v.push_back(static_cast<Tick>(gen() % 5000)); break;                 // the exact range and above
          default: v.push_back(i % 2 ? Tick{1} << 60 : Tick{3}); break;                 // far apart
        }
      }
      TwoPassMedian m;
      for (Tick t : v) m.Count(t);
      std::shuffle(v.begin(), v.end(), gen);  // the second pass may see another order
      for (Tick t : v) m.Collect(t);
      EXPECT_EQ(m.MedianSeconds(), SortedMedianS(v)) << "n = " << n << ", kind " << kind;
    }
  }
}

TEST(LinkSummary, StreamingEqualsDeliveringEverythingSortedByArrival) {
  ChannelConfig c;
  c.delay = UniformDelay{0.0, 0.09};  // up to 4.5 periods: heavy reordering
  c.loss_probability = 0.2;
  for (const ReceiverPolicy policy : {ReceiverPolicy::kRejectStale, ReceiverPolicy::kAcceptAll}) {
    Channel ch(c, 3, "sc");
    const auto sent = SendAll(ch, 20000, 0.02);
    // reference: all deliveries sorted by (arrival, k), through a receiver that never forgets
    std::vector<const Transmission*> delivered;
    for (const Transmission& t : sent) {
      if (!t.lost) delivered.push_back(&t);
    }
    std::sort(delivered.begin(), delivered.end(), [](const Transmission* a, const Transmission* b) {
      return std::pair(a->arrival_ns(), a->k) < std::pair(b->arrival_ns(), b->k);
    });
    Receiver reference(policy);
    std::vector<std::int64_t> expected;
    std::vector<Tick> delays;
    for (const Transmission* t : delivered) {
      if (reference.OnArrival(t->k) == Verdict::kAccepted) expected.push_back(t->k);
      delays.push_back(t->network_delay_ns);
    }
    std::vector<std::int64_t> accepted;
    LinkSummary summary(policy, [&](std::int64_t k) { accepted.push_back(k); });
    size_t most_in_flight = 0;
    for (const Transmission& t : sent) {
      summary.Add(t);
      most_in_flight = std::max(most_in_flight, summary.in_flight());
    }
    ChannelStats s = summary.Finish();
    EXPECT_EQ(accepted, expected);
    EXPECT_EQ(s.rejected, reference.rejected());
    EXPECT_GT(s.lost, 3000);
    EXPECT_LE(most_in_flight, 6u);  // the delay spans at most 4.5 periods
    const ChannelStats whole = Summarize(sent, policy);
    EXPECT_EQ(whole.delay_median_s, SortedMedianS(delays));
    EXPECT_EQ(whole.delay_min_s, TicksToSeconds(*std::min_element(delays.begin(), delays.end())));
    EXPECT_EQ(whole.delay_max_s, TicksToSeconds(*std::max_element(delays.begin(), delays.end())));
    if (policy == ReceiverPolicy::kRejectStale) {
      EXPECT_GT(s.rejected, 1000);
    }
  }
}

}  // namespace
}  // namespace twin::network
