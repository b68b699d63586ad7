#include "engine/serve/control_peer.h"

#include <array>
#include <chrono>
#include <optional>

#include "control/controller.h"
#include "engine/core/interrupt.h"
#include "network/wire.h"

namespace twin::engine {

namespace wire = network::wire;
using Clock = std::chrono::steady_clock;

namespace {

// the twin's welcome against this scene's: a mismatch names both values
void CheckWelcome(const wire::Welcome& w, const LoopConfig& config) {
  const control::DesignSpec& d = config.design;
  auto same = [](const char* what, long long twin, long long here) {
    if (twin != here) {
      throw PeerError(std::string("the twin serves another scene: ") + what + " = " + std::to_string(twin) +
                      " there, " + std::to_string(here) + " here");
    }
  };
  same("n", w.n, d.plant.B.rows());
  same("m", w.m, d.plant.B.cols());
  same("Δ (ns)", w.period_ns, core::SecondsToTicks(d.sampling.period_s));
  same("N1", w.N1, d.sampling.N1);
  same("N2", w.N2, d.sampling.N2);
}

class Peer {
 public:
  Peer(const LoopConfig& config, const PeerOptions& options, const std::atomic<bool>* stop)
      : config_(config), options_(options), stop_(stop), socket_(network::ParseEndpoint("0.0.0.0:0")) {}

  PeerResult Run() {
    Handshake();
    const control::Design design = control::DesignController(config_.design);
    control::SampledController controller = control::MakeController(options_.controller, design, config_.design.sampling.N1);
    const bool reject_stale = config_.network.sensor_to_controller.receiver == network::ReceiverPolicy::kRejectStale;
    for (;;) {
      if (!Receive()) continue;
      switch (msg_.type) {
        case wire::MessageType::kMeasurement: Keep(reject_stale); break;
        case wire::MessageType::kTick: Answer(controller); break;
        case wire::MessageType::kBye:
          result_.too_old_measurements = controller.updates_too_old();
          result_.status = msg_.bye.status;
          result_.last_k = msg_.bye.last_k;
          return result_;
        default: ++result_.dropped; break;
      }
    }
  }

 private:
  void Handshake() {
    const wire::Datagram hello = wire::EncodeHello();
    const Clock::time_point deadline = Clock::now() + Seconds(options_.timeout_s);
    Clock::time_point again = Clock::now();
    for (;;) {
      if (Clock::now() >= deadline) {
        throw PeerError("no twin answered at " + options_.twin.ToString() + " within " +
                        std::to_string(options_.timeout_s) + " s");
      }
      if (Clock::now() >= again) {
        socket_.SendTo(options_.twin, hello.data(), hello.size());
        again = Clock::now() + std::chrono::milliseconds(200);
      }
      if (!ReceiveAny(50) || msg_.type != wire::MessageType::kWelcome) continue;
      CheckWelcome(msg_.welcome, config_);
      expect_.session = msg_.session;
      expect_.n = msg_.welcome.n;
      expect_.m = msg_.welcome.m;
      result_.realtime = msg_.welcome.pace == wire::Pace::kRealtime;
      heard_ = Clock::now();
      return;
    }
  }

  // the next valid datagram from the twin within 100 ms
  bool Receive() {
    if (Clock::now() - heard_ >= Seconds(options_.timeout_s)) {
      throw PeerError("the twin at " + options_.twin.ToString() + " fell silent for " +
                      std::to_string(options_.timeout_s) + " s");
    }
    if (!ReceiveAny(100)) return false;
    heard_ = Clock::now();
    return true;
  }
  bool ReceiveAny(int timeout_ms) {
    if (stop_ && stop_->load()) throw core::Interrupted(core::StopSignal().load());
    network::Endpoint from;
    const long size = socket_.Receive(buffer_.data(), buffer_.size(), std::chrono::milliseconds(timeout_ms), from);
    if (size < 0) return false;
    if (from != options_.twin ||
        wire::Decode(buffer_.data(), static_cast<std::size_t>(size), expect_, msg_) != wire::Reject::kNone) {
      ++result_.dropped;
      return false;
    }
    return true;
  }

  void Keep(bool reject_stale) {
    ++result_.measurements;
    if (result_.realtime && options_.twin.IsLoopback()) {
      const std::int64_t now_ns =
          std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
      result_.measurement_path_s.push_back(1e-9 * static_cast<double>(now_ns - msg_.measurement.sent_ns));
    }
    if (reject_stale && newest_ && msg_.measurement.k <= newest_->k) {
      ++result_.stale_measurements;
      return;
    }
    std::swap(previous_, newest_);
    if (!newest_) newest_.emplace();
    newest_->k = msg_.measurement.k;
    newest_->x = Eigen::Map<const Eigen::VectorXd>(msg_.measurement.x.data(),
                                                   static_cast<Eigen::Index>(msg_.measurement.x.size()));
  }

  void Answer(control::SampledController& controller) {
    const std::int64_t k = msg_.tick.k;
    if (k == answered_k_) {
      socket_.SendTo(options_.twin, command_.data(), command_.size());
      return;
    }
    if (k != answered_k_ + 1) {
      ++result_.dropped;
      return;
    }
    // a measurement taken at s_k itself (τsc = 0) is used from the next update on
    const std::optional<control::Measurement>& usable = newest_ && newest_->k >= k ? previous_ : newest_;
    const control::ControlUpdate upd = controller.Update(k, usable ? &*usable : nullptr);
    wire::Command c;
    c.k = k;
    c.peer_sent_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
    c.u.assign(upd.u.data(), upd.u.data() + upd.u.size());
    c.x_gain.assign(upd.x_used.data(), upd.x_used.data() + upd.x_used.size());
    command_ = wire::EncodeCommand(expect_.session, c);
    socket_.SendTo(options_.twin, command_.data(), command_.size());
    answered_k_ = k;
    ++result_.commands;
  }

  static Clock::duration Seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }

  const LoopConfig& config_;
  PeerOptions options_;
  const std::atomic<bool>* stop_;
  network::UdpSocket socket_;
  wire::Expect expect_;
  wire::Message msg_;
  std::array<std::uint8_t, wire::kMaxDatagramBytes> buffer_{};
  Clock::time_point heard_;
  std::optional<control::Measurement> newest_, previous_;
  std::int64_t answered_k_ = -1;
  wire::Datagram command_;
  PeerResult result_;
};

}  // namespace

PeerResult RunControlPeer(const LoopConfig& config, const PeerOptions& options, const std::atomic<bool>* stop) {
  return Peer(config, options, stop).Run();
}

}  // namespace twin::engine
