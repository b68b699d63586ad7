// The links' effects (network/channel_effects.h) on the packets, counted against the
// samples: jamming drops exactly the packets sent while the jammer is on, deception
// adds its bias and ramp to what arrives, the quantizers put every delivered value on
// their lattice within their error bound.
#include "network/channel_effects.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/loop/closed_loop.h"
#include "loop/loop_test_util.h"

namespace twin::engine {
namespace {

using loop_test::RunScene;

const std::string kSc = "network.sensor_to_controller.";
// ground truth without noise: what the sensor sends is x(s_k), D_k after s_k
const std::vector<std::string> kTruth = {"sensing.source=ground_truth", "simulation.duration_s=5"};

std::vector<std::string> With(std::vector<std::string> v, const std::string& more) {
  v.push_back(more);
  return v;
}

const network::EffectCounts& Counts(const RunResult& r, const std::string& name) {
  for (const network::EffectCounts& c : r.sensor_to_controller_effects)
    if (c.name == name) return c;
  throw std::runtime_error("no effect " + name);
}

TEST(ChannelEffects, JammingDropsExactlyThePacketsSentWhileTheJammerIsOn) {
  const double period = 0.7, duty = 0.3, start = 1.1;
  const RunResult r =
      RunScene("scenes/nipvss.yaml", With(kTruth, kSc + "jamming={period_s: 0.7, duty: 0.3, start_s: 1.1}"));
  ASSERT_EQ(r.status, RunStatus::kOk);
  std::int64_t jammed = 0;
  for (const SampleRecord& s : r.samples) {
    const double entry = s.t_s + s.processing_s;
    const bool on = entry >= start && std::fmod(entry - start, period) < duty * period;
    EXPECT_EQ(s.sc_lost, on) << "k = " << s.k << ", sent at " << entry;
    jammed += on;
  }
  EXPECT_GT(jammed, 50);
  EXPECT_EQ(Counts(r, "jamming").dropped, jammed);
  EXPECT_EQ(r.sensor_to_controller.lost, jammed);  // the scene loses nothing else
}

TEST(ChannelEffects, DeceptionAddsItsBiasAndRampToWhatArrives) {
  const RunResult r = RunScene(
      "scenes/nipvss.yaml",
      With(kTruth, kSc + "deception={entries: [0, 3], bias: [0.01, 0], ramp_per_s: [0, 0.2], start_s: 2, end_s: 3.5}"));
  ASSERT_EQ(r.status, RunStatus::kOk);
  std::int64_t deceived = 0, checked = 0;
  for (const SampleRecord& s : r.samples) {
    const double entry = s.t_s + s.processing_s;
    const bool on = entry >= 2 && entry < 3.5;
    deceived += on && !s.sc_lost;
    if (s.used_k < 0) continue;
    const SampleRecord& j = r.samples[static_cast<size_t>(s.used_k)];
    const double sent_j = j.t_s + j.processing_s;
    const bool changed = sent_j >= 2 && sent_j < 3.5;
    const Eigen::VectorXd d = s.x_used - j.x_measured;
    EXPECT_NEAR(d(0), changed ? 0.01 : 0.0, 1e-12) << s.k;
    EXPECT_NEAR(d(3), changed ? 0.2 * (sent_j - 2) : 0.0, 1e-9) << s.k;
    EXPECT_EQ(d(1), 0.0);
    EXPECT_EQ(d(2), 0.0);
    ++checked;
  }
  EXPECT_GT(checked, 200);
  EXPECT_EQ(Counts(r, "deception").changed, deceived);
}

TEST(ChannelEffects, AUniformQuantizerPutsWhatArrivesOnItsLattice) {
  const RunResult r = RunScene(
      "scenes/nipvss.yaml",
      With(kTruth, kSc + "quantizer={type: uniform, bits: 8, min: [-0.5, -0.1, -2, -5], max: [0.5, 0.1, 2, 5]}"));
  ASSERT_EQ(r.status, RunStatus::kOk);
  const std::vector<double> lo = {-0.5, -0.1, -2, -5}, hi = {0.5, 0.1, 2, 5};
  for (const SampleRecord& s : r.samples) {
    if (s.used_k < 0) continue;
    const SampleRecord& j = r.samples[static_cast<size_t>(s.used_k)];
    for (int i = 0; i < 4; ++i) {
      const double q = (hi[i] - lo[i]) / 255, level = (s.x_used(i) - lo[i]) / q;
      EXPECT_NEAR(level, std::round(level), 1e-6) << s.k << " " << i;
      EXPECT_LE(std::abs(s.x_used(i) - std::clamp(j.x_measured(i), lo[i], hi[i])), q / 2 + 1e-12) << s.k << " " << i;
    }
  }
  EXPECT_EQ(Counts(r, "quantizer").packets, r.sensor_to_controller.sent);
}

// a replay with the original time stamps: every copy is a packet the receiver has seen
// (a duplicate) or older than the newest it accepted (stale); with block_genuine the
// genuine packets of the replay's window are lost
TEST(ChannelEffects, AReplayIsRecordedSentAgainAndRefusedByTheReceiver) {
  for (const bool block : {true, false}) {
    const RunResult r =
        RunScene("scenes/nipvss.yaml",
                 With(kTruth, kSc + "replay={record_start_s: 1, record_s: 0.6, replay_start_s: 2.5, block_genuine: " +
                                  std::string(block ? "true" : "false") + "}"));
    ASSERT_TRUE(r.replay);
    std::int64_t recorded = 0, blocked = 0;
    for (const SampleRecord& s : r.samples) {
      const double entry = s.t_s + s.processing_s;
      recorded += entry >= 1 && entry < 1.6;
      const bool in_replay = entry >= 2.5 && entry < 3.1;
      blocked += block && in_replay;
      EXPECT_EQ(s.sc_lost, block && in_replay) << "k = " << s.k;
    }
    EXPECT_EQ(r.replay->recorded, recorded);
    EXPECT_EQ(r.replay->blocked, blocked);
    EXPECT_EQ(r.replay->replayed, recorded);  // all arrive before the run's end
    EXPECT_EQ(r.replay->accepted, 0);
    EXPECT_EQ(r.replay->stale + r.replay->duplicates, r.replay->replayed);
    EXPECT_EQ(r.sensor_to_controller.lost, blocked);
    if (block) continue;
    // beside the genuine stream the copies change nothing: the same run to the last bit
    const RunResult plain = RunScene("scenes/nipvss.yaml", kTruth);
    ASSERT_EQ(plain.samples.size(), r.samples.size());
    for (size_t i = 0; i < r.samples.size(); ++i) {
      EXPECT_EQ(plain.samples[i].u, r.samples[i].u) << i;
      EXPECT_EQ(plain.samples[i].x_true, r.samples[i].x_true) << i;
    }
  }
}

TEST(ChannelEffects, TheQuantizersErrorsAreThoseOfTheirDefinition) {
  // uniform: over a slow ramp within range the error is uniform on ±q/2, variance
  // q²/12; beyond the range the values are clipped and counted
  network::UniformQuantizer u;
  u.bits = 6;
  u.min = {-1};
  u.max = {1};
  auto effect = u.Make();
  const double q = 2.0 / 63;
  const int n = 200000;
  double sum2 = 0;
  for (int i = 0; i < n; ++i) {
    std::vector<double> v = {-1 + 2.0 * (i + 0.5) / n};
    const double x = v[0];
    EXPECT_EQ(effect->Apply(0, v).saturated, 0);
    sum2 += (v[0] - x) * (v[0] - x);
  }
  EXPECT_NEAR(sum2 / n, q * q / 12, 0.01 * q * q / 12);
  std::vector<double> beyond = {1.5, -3};
  EXPECT_EQ(effect->Apply(0, beyond).saturated, 2);
  EXPECT_EQ(beyond, (std::vector<double>{1, -1}));
  // logarithmic: the sector bound |Q(v) − v| ≤ δ|v|, reached at the cells' ends, and
  // levels ±u0 ρ^j
  network::LogarithmicQuantizer g;
  g.rho = 0.8;
  g.u0 = 0.5;
  const double delta = (1 - g.rho) / (1 + g.rho);
  auto level = [&g](double v) {
    bool clipped = false;
    const double l = g.Level(0, v, clipped);
    EXPECT_FALSE(clipped);
    return l;
  };
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const double v = std::pow(10.0, -4 + 6.0 * i / n) * (i % 2 ? -1 : 1);
    const double l = level(v);
    worst = std::max(worst, std::abs(l - v) / std::abs(v));
    const double j = std::log(std::abs(l) / g.u0) / std::log(g.rho);
    EXPECT_NEAR(j, std::round(j), 1e-9) << v;
    EXPECT_EQ(std::signbit(l), std::signbit(v));
  }
  EXPECT_LE(worst, delta * (1 + 1e-12));
  EXPECT_GT(worst, 0.999 * delta);
  EXPECT_EQ(level(0.0), 0.0);
}

}  // namespace
}  // namespace twin::engine
