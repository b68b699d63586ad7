// `twin serve` in lockstep (engine/serve/serve_session.h), in process: with the built-in
// controller as the peer the run is RunClosedLoop's; a seeded fuzzer's 10^5 malformed
// datagrams from the pinned peer are each counted and none is trusted; a silent peer
// ends the run as controller_lost within the timeout; a peer for another scene is told
// what differs.
#include <gtest/gtest.h>

#include <chrono>
#include <exception>
#include <optional>
#include <random>
#include <thread>

#include "control/controller.h"
#include "engine/scene/scene.h"
#include "engine/serve/control_peer.h"
#include "engine/serve/serve_session.h"
#include "network/wire.h"
#include "scene_test_util.h"

namespace twin::engine {
namespace {

namespace wire = network::wire;
using testing::SourcePath;

RunResult Direct(const Scene& scene) {
  RunOptions o;
  o.controller = scene.simulation.controller;
  return RunClosedLoop(scene, o);
}

Scene Reordering(const std::string& controller, double duration_s) {
  return LoadScene(SourcePath("scenes/faults/reordering_jitter.yaml"),
                   {"simulation.controller=" + controller, "simulation.duration_s=" + std::to_string(duration_s)});
}

ServeOptions Loopback(double silence_s = 5) {
  ServeOptions o;
  o.listen = network::ParseEndpoint("127.0.0.1:0");
  o.connect_timeout_s = 10;
  o.silence_timeout_s = silence_s;
  return o;
}

// the serving twin on a thread of its own: it waits for a peer and runs the scene
struct Twin {
  Twin(const Scene& scene, const ServeOptions& options) : session(scene, options) {
    thread = std::thread([this, &scene] {
      try {
        session.AwaitPeer(nullptr);
        RunOptions o;
        session.Connect(o);
        result = RunClosedLoop(scene, o);
        session.Bye(result.status);
      } catch (...) {
        error = std::current_exception();
      }
    });
  }
  void Join() {
    thread.join();
    if (error) std::rethrow_exception(error);
  }
  ~Twin() {
    if (thread.joinable()) thread.join();
  }
  ServeSession session;
  std::thread thread;
  RunResult result;
  std::exception_ptr error;
};

void ExpectSameRun(const RunResult& served, const RunResult& direct) {
  ASSERT_EQ(served.status, direct.status);
  ASSERT_EQ(served.samples.size(), direct.samples.size());
  for (size_t i = 0; i < direct.samples.size(); ++i) {
    const SampleRecord &a = served.samples[i], &b = direct.samples[i];
    ASSERT_EQ(a.u, b.u) << "k = " << i;
    ASSERT_EQ(a.x_gain, b.x_gain) << "k = " << i;
    ASSERT_EQ(a.used_k, b.used_k) << "k = " << i;
    ASSERT_EQ(a.x_true, b.x_true) << "k = " << i;
  }
  EXPECT_EQ(served.sensor_to_controller.rejected, direct.sensor_to_controller.rejected);
}

TEST(Serve, LockstepWithTheBuiltInPeerIsTheRunItself) {
  for (const char* controller : {"predictor", "lqr"}) {
    const Scene scene = Reordering(controller, 4);
    const RunResult direct = Direct(scene);
    ASSERT_GT(direct.sensor_to_controller.rejected, 0) << "the scene reorders, so the receivers' rules are tried";
    Twin twin(scene, Loopback());
    PeerOptions p;
    p.twin = twin.session.local();
    p.controller = controller;
    const PeerResult peer = RunControlPeer(scene, p, nullptr);
    twin.Join();
    ExpectSameRun(twin.result, direct);
    EXPECT_EQ(peer.commands, static_cast<std::int64_t>(direct.samples.size()));
    EXPECT_EQ(peer.last_k, twin.session.last_command_k());
    EXPECT_EQ(twin.session.dropped().total(), 0);
  }
}

// The test's own peer: the protocol by hand, the LQR law of the registry, and before
// each command `burst` datagrams that no twin may take, one mutation class each.
class FuzzingPeer {
 public:
  FuzzingPeer(const Scene& scene, network::Endpoint twin, int burst)
      : twin_(twin), burst_(burst), socket_(network::ParseEndpoint("127.0.0.1:0")),
        controller_(control::MakeController("lqr", control::DesignController(scene.design), scene.design.sampling.N1)) {}

  // the run's end: its bye
  void Run(std::int64_t silent_after_k = -1) {
    Send(wire::EncodeHello());
    for (;;) {
      const Message* m = Next();
      if (!m) continue;
      if (m->type == wire::MessageType::kWelcome) {
        expect_ = {m->session, m->welcome.n, m->welcome.m};
      } else if (m->type == wire::MessageType::kMeasurement) {
        previous_ = newest_;
        newest_ = control::Measurement{m->measurement.k, Eigen::Map<const Eigen::VectorXd>(m->measurement.x.data(), 4)};
      } else if (m->type == wire::MessageType::kTick) {
        if (silent_after_k >= 0 && m->tick.k > silent_after_k) continue;  // the peer hangs
        Answer(m->tick.k);
      } else if (m->type == wire::MessageType::kBye) {
        return;
      }
    }
  }
  std::int64_t bad_sent = 0, flood_sent = 0;
  // no bad datagrams before this update's command (in real time the last update's
  // command, and what comes before it, may arrive after the run's end)
  std::int64_t quiet_from_k = std::numeric_limits<std::int64_t>::max();
  bool flood = true;  // 500 datagrams from another port at k = 10

 private:
  using Message = wire::Message;
  const Message* Next() {
    network::Endpoint from;
    const long n = socket_.Receive(buffer_.data(), buffer_.size(), std::chrono::seconds(1), from);
    if (n < 0) return nullptr;
    return wire::Decode(buffer_.data(), static_cast<size_t>(n), expect_, msg_) == wire::Reject::kNone ? &msg_ : nullptr;
  }
  void Send(const wire::Datagram& d) { socket_.SendTo(twin_, d.data(), d.size()); }

  void Answer(std::int64_t k) {
    if (k == answered_k_) return Send(answer_);  // the twin asks again: its command was lost
    const std::optional<control::Measurement>& usable = newest_ && newest_->k >= k ? previous_ : newest_;
    const control::ControlUpdate upd = controller_.Update(k, usable ? &*usable : nullptr);
    wire::Command c{k, 0, {upd.u[0]}, {}};
    if (upd.x_used.size()) c.x_gain.assign(upd.x_used.data(), upd.x_used.data() + 4);
    const wire::Datagram valid = wire::EncodeCommand(expect_.session, c);
    for (int i = 0; i < burst_ && k < quiet_from_k; ++i, ++bad_sent) Send(Mutated(valid, c));
    if (k == 10 && flood && burst_ > 0) Flood();
    Send(valid);
    answered_k_ = k;
    answer_ = valid;
  }

  // one datagram the twin must refuse, of a class drawn from the seeded generator
  wire::Datagram Mutated(wire::Datagram d, wire::Command c) {
    std::uniform_int_distribution<int> pick(0, 10), byte(0, 255);
    auto u64 = [this] { return std::uniform_int_distribution<std::uint64_t>()(rng_); };
    switch (pick(rng_)) {
      case 0: d.resize(std::uniform_int_distribution<size_t>(0, d.size() - 1)(rng_)); break;
      case 1:
        for (int n = std::uniform_int_distribution<int>(1, 1100)(rng_); n > 0; --n) d.push_back(byte(rng_));
        break;
      case 2: d[std::uniform_int_distribution<size_t>(0, 3)(rng_)] ^= 1 + byte(rng_) % 255; break;
      case 3: d[4] = static_cast<std::uint8_t>(2 + byte(rng_) % 250); break;
      case 4: {  // another type: known ones (of other sizes) and unknown ones
        const std::uint8_t types[] = {0, 1, 2, 3, 4, 6, 7, 200};
        d[6] = types[byte(rng_) % 8], d[7] = 0;
        break;
      }
      case 5: return wire::EncodeCommand(expect_.session ^ (1 + u64() % 1000), c);
      case 6: {
        const std::int64_t offsets[] = {-1, 1, -2, 2, -1000, 1 << 30, std::numeric_limits<std::int64_t>::min()};
        c.k += offsets[std::uniform_int_distribution<int>(0, 6)(rng_)];
        return wire::EncodeCommand(expect_.session, c);
      }
      case 7: {
        const double bad[] = {std::nan(""), -std::numeric_limits<double>::infinity(), std::nan("7")};
        if (c.x_gain.empty() || byte(rng_) % 2) {
          c.u[0] = bad[byte(rng_) % 3];
        } else {
          c.x_gain[byte(rng_) % 4] = bad[byte(rng_) % 3];
        }
        return wire::EncodeCommand(expect_.session, c);
      }
      case 8: d[36] = static_cast<std::uint8_t>(2 + byte(rng_) % 250); break;  // m
      case 9: return wire::EncodeTick(expect_.session, {c.k, 0});               // a type the twin does not take
      default: {
        wire::Datagram junk(std::uniform_int_distribution<size_t>(0, 1500)(rng_));
        for (auto& b : junk) b = static_cast<std::uint8_t>(byte(rng_));
        return junk;
      }
    }
    return d;
  }

  // datagrams from another port: dropped as another peer's, however many
  void Flood() {
    network::UdpSocket other(network::ParseEndpoint("127.0.0.1:0"));
    const wire::Datagram hello = wire::EncodeHello();
    for (int i = 0; i < 500; ++i, ++flood_sent) other.SendTo(twin_, hello.data(), hello.size());
  }

  network::Endpoint twin_;
  int burst_;
  network::UdpSocket socket_;
  control::SampledController controller_;
  wire::Expect expect_;
  Message msg_;
  std::array<std::uint8_t, 4096> buffer_{};
  std::optional<control::Measurement> newest_, previous_;
  std::mt19937_64 rng_{20261222};
  std::int64_t answered_k_ = -1;
  wire::Datagram answer_;
};

TEST(Serve, EveryMalformedDatagramIsCountedAndNoneIsTrusted) {
  // 2001 updates, 50 bad datagrams before each command: 10^5 (a burst the default
  // receive buffer holds: the count is exact)
  const Scene scene = Reordering("lqr", 40);
  const RunResult direct = Direct(scene);
  Twin twin(scene, Loopback());
  FuzzingPeer peer(scene, twin.session.local(), 50);
  peer.Run();
  twin.Join();
  ExpectSameRun(twin.result, direct);
  const DroppedDatagrams& d = twin.session.dropped();
  EXPECT_GE(peer.bad_sent, 100000);
  EXPECT_EQ(d.total() - d.other_peer, peer.bad_sent);
  EXPECT_GT(d.other_peer, 0);
  EXPECT_LE(d.other_peer, peer.flood_sent);
  for (size_t r = 1; r < d.malformed.size(); ++r) {
    EXPECT_GT(d.malformed[r], 0) << "no datagram was refused for " << wire::ToString(static_cast<wire::Reject>(r));
  }
  EXPECT_GT(d.stale, 0);
  EXPECT_GT(d.outside_window, 0);
  EXPECT_GT(d.unexpected, 0);
}

TEST(Serve, ASilentPeerEndsTheRunAsControllerLostWithinTheTimeout) {
  const Scene scene = Reordering("lqr", 20);
  Twin twin(scene, Loopback(0.3));
  FuzzingPeer peer(scene, twin.session.local(), 0);
  const auto start = std::chrono::steady_clock::now();
  std::thread answering([&peer] { peer.Run(20); });
  twin.Join();
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  answering.join();  // the twin's bye ends it
  EXPECT_EQ(twin.result.status, RunStatus::kControllerLost);
  EXPECT_EQ(twin.session.last_command_k(), 20);
  ASSERT_EQ(twin.result.samples.size(), 21u) << "the samples up to the last command, each complete";
  for (const SampleRecord& s : twin.result.samples) EXPECT_EQ(s.u.size(), 1);
  EXPECT_DOUBLE_EQ(twin.result.end_time_s, 21 * 0.02);
  EXPECT_LT(waited_s, 5.0);
  EXPECT_EQ(twin.session.Summary()["lost"], "silent for 0.300000 s");
}

TEST(Serve, APeerOfAnotherSceneIsToldWhatDiffers) {
  const Scene scene = Reordering("lqr", 2);
  Twin twin(scene, Loopback(0.5));
  const Scene other = LoadScene(SourcePath("scenes/faults/reordering_jitter.yaml"), {"sampling.period_s=0.025"});
  PeerOptions p;
  p.twin = twin.session.local();
  p.controller = "lqr";
  try {
    RunControlPeer(other, p, nullptr);
    ADD_FAILURE() << "a peer of Δ = 25 ms connected to a twin of Δ = 20 ms";
  } catch (const PeerError& e) {
    EXPECT_STREQ(e.what(), "the twin serves another scene: Δ (ns) = 20000000 there, 25000000 here");
  }
  twin.Join();
  EXPECT_EQ(twin.result.status, RunStatus::kControllerLost);
}

TEST(Serve, OnlyLoopbackIsServedUnlessRemoteIsAllowed) {
  const Scene scene = Reordering("lqr", 1);
  ServeOptions o = Loopback();
  o.listen = network::ParseEndpoint("0.0.0.0:0");
  EXPECT_THROW(ServeSession(scene, o), network::UdpError);
  o.allow_remote = true;
  EXPECT_NO_THROW(ServeSession(scene, o));
}

}  // namespace
}  // namespace twin::engine

namespace twin::engine {
namespace {

ServeOptions RealTime(double silence_s = 5) {
  ServeOptions o = Loopback(silence_s);
  o.pace = wire::Pace::kRealtime;
  return o;
}

TEST(Serve, RealTimeKeepsPaceAndTakesEachCommandAsItComes) {
  const Scene scene = Reordering("lqr", 2);
  Twin twin(scene, RealTime());
  PeerOptions p;
  p.twin = twin.session.local();
  p.controller = "lqr";
  const auto start = std::chrono::steady_clock::now();
  const PeerResult peer = RunControlPeer(scene, p, nullptr);
  twin.Join();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(wall_s, 2.0) << "a real-time run of 2 s cannot end sooner";
  EXPECT_TRUE(peer.realtime);
  EXPECT_EQ(peer.measurement_path_s.size(), static_cast<size_t>(peer.measurements));
  ASSERT_EQ(twin.result.status, RunStatus::kOk);
  // the update at the end instant has no command: none can come before the end
  ASSERT_EQ(twin.result.samples.size(), 100u);
  const nlohmann::json s = twin.session.Summary();
  EXPECT_EQ(s["pace"], "realtime");
  EXPECT_TRUE(s["scheduler"].contains("policy")) << s["scheduler"];
  EXPECT_GT(s["lateness_s"]["count"].get<int>(), 300) << "every event waited for its instant";
  EXPECT_EQ(s["command_path_s"]["count"].get<int>(), 100) << "twin control's clock is this host's";
  EXPECT_LE(s["overrun_bursts"], s["overruns"]);
  EXPECT_EQ(s["overrun_bursts"] > 0, s["overruns"] > 0);
  for (const SampleRecord& r : twin.result.samples) {
    ASSERT_EQ(r.u.size(), 1) << "k = " << r.k << ": its command came on loopback";
    // the LQR's gain acts on the measurement it used, which the twin recorded as its own
    if (r.used_k >= 0) {
      EXPECT_EQ(r.x_gain, r.x_used) << "k = " << r.k;
    }
  }
}

TEST(Serve, OverrunsThatFollowEachOtherAreOneBurst) {
  const Scene scene = Reordering("lqr", 1);
  ServeOptions o = RealTime();
  o.overrun_s = 1e-12;  // every event is later than this
  Twin twin(scene, o);
  PeerOptions p;
  p.twin = twin.session.local();
  p.controller = "lqr";
  RunControlPeer(scene, p, nullptr);
  twin.Join();
  ASSERT_EQ(twin.result.status, RunStatus::kOk);
  const nlohmann::json s = twin.session.Summary();
  const std::int64_t events = s["lateness_s"]["count"], overruns = s["overruns"], bursts = s["overrun_bursts"];
  EXPECT_GE(overruns, events - 2) << s.dump();
  // a burst ends only at an event on time
  EXPECT_GE(bursts, 1);
  EXPECT_LE(bursts, events - overruns + 1) << s.dump();
}

TEST(Serve, RealTimeCountsEveryMalformedDatagramToo) {
  const Scene scene = Reordering("lqr", 2);
  Twin twin(scene, RealTime());
  FuzzingPeer peer(scene, twin.session.local(), 50);
  peer.quiet_from_k = 100;
  peer.flood = false;
  peer.Run();
  twin.Join();
  EXPECT_EQ(twin.result.status, RunStatus::kOk);
  const DroppedDatagrams& d = twin.session.dropped();
  EXPECT_EQ(d.total() - d.other_peer, peer.bad_sent) << twin.session.Summary().dump();
  EXPECT_GT(d.stale, 0);
  EXPECT_GT(d.outside_window, 0);
  EXPECT_EQ(twin.session.Summary()["commands"], 100) << "the commands taken, one an update before the end";
  for (const SampleRecord& r : twin.result.samples) ASSERT_EQ(r.u.size(), 1) << "k = " << r.k;
}

TEST(Serve, RealTimeEndsAsControllerLostWhenThePeerFallsSilent) {
  const Scene scene = Reordering("lqr", 20);
  Twin twin(scene, RealTime(0.3));
  FuzzingPeer peer(scene, twin.session.local(), 0);
  std::thread answering([&peer] { peer.Run(20); });
  twin.Join();
  answering.join();
  EXPECT_EQ(twin.result.status, RunStatus::kControllerLost);
  EXPECT_EQ(twin.session.last_command_k(), 20);
  // the run went on while the timeout ran: the samples after the last command have none
  ASSERT_GT(twin.result.samples.size(), 21u);
  for (const SampleRecord& r : twin.result.samples) {
    EXPECT_EQ(r.u.size() == 1, r.k <= 20) << "k = " << r.k;
    if (r.k > 20) {
      EXPECT_TRUE(r.ca_lost) << "k = " << r.k;
    }
  }
  EXPECT_GT(twin.result.end_time_s, 21 * 0.02 + 0.25);
  EXPECT_LT(twin.result.end_time_s, 21 * 0.02 + 2.0);
}

}  // namespace
}  // namespace twin::engine
