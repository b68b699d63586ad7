#include "engine/serve/serve_session.h"

#include <algorithm>
#include <random>

#include "engine/core/interrupt.h"

namespace twin::engine {

namespace wire = network::wire;
using network::UdpError;

namespace {

// the peer as the run's law: every update asks it, with or without a measurement
class PeerLaw : public control::ControllerLaw {
 public:
  explicit PeerLaw(ServeSession& session) : session_(session) {}
  control::LawOutput Compute(std::int64_t k, int, const control::Vector&, const control::InputLog&) const override {
    const wire::Command& c = session_.Exchange(k);
    control::LawOutput out;
    out.u = ToVector(c.u);
    out.x_used = ToVector(c.x_gain);
    return out;
  }
  control::Vector WithoutMeasurement(std::int64_t k, int) const override { return ToVector(session_.Exchange(k).u); }

 private:
  static control::Vector ToVector(const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  ServeSession& session_;
};

std::uint64_t RandomSession() {
  std::random_device device;
  std::uint64_t id = 0;
  while (id == 0) id = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  return id;
}

nlohmann::json Quantiles(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  auto at = [&v](double q) { return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))]; };
  return {{"count", v.size()}, {"median", at(0.5)}, {"p99", at(0.99)}, {"max", v.back()}};
}

}  // namespace

std::int64_t DroppedDatagrams::total() const {
  std::int64_t sum = other_peer + stale + outside_window + unexpected;
  for (std::int64_t c : malformed) sum += c;
  return sum;
}

ServeSession::ServeSession(const LoopConfig& config, const ServeOptions& options)
    : config_(config), options_(options), socket_([&options] {
        if (!options.listen.IsLoopback() && !options.allow_remote) {
          throw UdpError("--listen " + options.listen.ToString() +
                         " is not a loopback address: give --allow-remote to serve other hosts");
        }
        return options.listen;
      }()) {
  const control::DesignSpec& d = config.design;
  expect_.n = static_cast<std::uint32_t>(d.plant.B.rows());
  expect_.m = static_cast<std::uint32_t>(d.plant.B.cols());
  wire::Welcome w;
  w.n = expect_.n;
  w.m = expect_.m;
  w.period_ns = core::SecondsToTicks(d.sampling.period_s);
  w.N1 = d.sampling.N1;
  w.N2 = d.sampling.N2;
  w.pace = wire::Pace::kLockstep;
  w.duration_ns = core::SecondsToTicks(config.simulation.duration_s);
  expect_.session = RandomSession();
  welcome_ = wire::EncodeWelcome(expect_.session, w);
}

bool ServeSession::Receive(int timeout_ms, wire::Message& msg) {
  network::Endpoint from;
  const long size = socket_.Receive(buffer_.data(), buffer_.size(), timeout_ms, from);
  if (size < 0) return false;
  if (from != peer_) {
    ++dropped_.other_peer;
    return false;
  }
  const wire::Reject r = wire::Decode(buffer_.data(), static_cast<std::size_t>(size), expect_, msg);
  if (r != wire::Reject::kNone) {
    ++dropped_.malformed[static_cast<size_t>(r)];
    return false;
  }
  last_heard_ = Clock::now();
  if (msg.type == wire::MessageType::kHello) {
    Send(welcome_);  // the peer missed the welcome: it asks again
    return false;
  }
  return true;
}

void ServeSession::AwaitPeer(const std::atomic<bool>* stop) {
  stop_ = stop;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.connect_timeout_s));
  for (;;) {
    if (stop && stop->load()) throw core::Interrupted(core::StopSignal().load());
    if (Clock::now() >= deadline) {
      throw UdpError("no controller said hello on " + local().ToString() + " within " +
                     std::to_string(options_.connect_timeout_s) + " s");
    }
    network::Endpoint from;
    const long size = socket_.Receive(buffer_.data(), buffer_.size(), 100, from);
    if (size < 0) continue;
    wire::Message msg;
    if (wire::Decode(buffer_.data(), static_cast<std::size_t>(size), expect_, msg) != wire::Reject::kNone ||
        msg.type != wire::MessageType::kHello) {
      ++dropped_.unexpected;
      continue;
    }
    peer_ = from;
    last_heard_ = Clock::now();
    Send(welcome_);
    return;
  }
}

const wire::Command& ServeSession::Exchange(std::int64_t k) {
  const wire::Datagram tick = wire::EncodeTick(expect_.session, {k, k * core::SecondsToTicks(config_.design.sampling.period_s)});
  const Clock::time_point sent = Clock::now();
  Clock::time_point resend = sent;
  const auto seconds = [](double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); };
  for (;;) {
    const Clock::time_point now = Clock::now();
    if (stop_ && stop_->load()) throw NoCommand{k, true};
    if (now - last_heard_ >= seconds(options_.silence_timeout_s)) {
      lost_reason_ = "silent for " + std::to_string(options_.silence_timeout_s) + " s";
      throw NoCommand{k, false};
    }
    if (now >= resend) {
      Send(tick);
      // well before the peer counts as silent
      resend = now + seconds(std::min(options_.tick_resend_s, options_.silence_timeout_s / 4));
    }
    const auto wait = std::min(resend, last_heard_ + seconds(options_.silence_timeout_s)) - now;
    const int wait_ms = static_cast<int>(std::clamp<std::int64_t>(
        std::chrono::duration_cast<std::chrono::milliseconds>(wait).count() + 1, 1, 100));
    if (!Receive(wait_ms, msg_)) continue;
    switch (msg_.type) {
      case wire::MessageType::kCommand:
        if (msg_.command.k == k) {
          last_command_k_ = k;
          response_s_.push_back(std::chrono::duration<double>(Clock::now() - sent).count());
          return msg_.command;
        }
        ++(msg_.command.k < k ? dropped_.stale : dropped_.outside_window);
        break;
      case wire::MessageType::kBye:
        lost_reason_ = "said bye";
        throw NoCommand{k, false};
      default: ++dropped_.unexpected; break;
    }
  }
}

void ServeSession::SendMeasurement(const SampleRecord& s, Tick arrival_ns) {
  out_.k = s.k;
  out_.s_ns = s.k * core::SecondsToTicks(config_.design.sampling.period_s);
  out_.sent_ns = arrival_ns;
  out_.detected = s.detected;
  out_.x.assign(s.x_measured.data(), s.x_measured.data() + s.x_measured.size());
  Send(wire::EncodeMeasurement(expect_.session, out_));
}

void ServeSession::Connect(RunOptions& options) {
  options.law = [this](const LoopConfig&, const control::Design&) {
    return std::make_unique<PeerLaw>(*this);
  };
  options.measurement_sink = [this](const SampleRecord& s, Tick arrival_ns) { SendMeasurement(s, arrival_ns); };
}

void ServeSession::Bye(RunStatus status) {
  const wire::Datagram bye = wire::EncodeBye(expect_.session, {static_cast<std::uint32_t>(status), last_command_k_});
  // twice: a lost bye costs the peer its timeout only
  Send(bye);
  Send(bye);
}

nlohmann::json ServeSession::Summary() const {
  nlohmann::json dropped = {{"other_peer", dropped_.other_peer},
                            {"stale", dropped_.stale},
                            {"outside_window", dropped_.outside_window},
                            {"unexpected", dropped_.unexpected}};
  for (size_t r = 1; r < dropped_.malformed.size(); ++r) {
    dropped[wire::ToString(static_cast<wire::Reject>(r))] = dropped_.malformed[r];
  }
  dropped["total"] = dropped_.total();
  return {{"pace", "lockstep"},
          {"listen", local().ToString()},
          {"peer", peer_.ToString()},
          {"protocol_version", wire::kVersion},
          {"commands", response_s_.size()},
          {"last_command_k", last_command_k_},
          {"lost", lost_reason_.empty() ? nlohmann::json(nullptr) : nlohmann::json(lost_reason_)},
          {"peer_response_s", Quantiles(response_s_)},
          {"dropped", dropped}};
}

}  // namespace twin::engine
