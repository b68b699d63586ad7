#include "network/channel.h"

#include <gtest/gtest.h>

#include <cmath>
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
  SendAll(a, 500, 0.02);
  SendAll(b, 500, 0.02);
  SendAll(other, 500, 0.02);
  SendAll(other_name, 500, 0.02);
  auto same = [](const Trace& x, const Trace& y) {
    if (x.size() != y.size()) return false;
    for (const auto& [k, e] : x) {
      const auto& f = y.at(k);
      if (e.lost != f.lost || e.delay_ns != f.delay_ns) return false;
    }
    return true;
  };
  EXPECT_TRUE(same(a.realized(), b.realized()));
  EXPECT_FALSE(same(a.realized(), other.realized()));
  EXPECT_FALSE(same(a.realized(), other_name.realized()));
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
    WriteTraceCsv(out, {{"sc", &original.realized()}});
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

}  // namespace
}  // namespace twin::network
