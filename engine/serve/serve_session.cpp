#include "engine/serve/serve_session.h"

#include <sys/prctl.h>

#include <algorithm>
#include <random>

#include "engine/core/interrupt.h"

namespace twin::engine {

namespace wire = network::wire;
using network::UdpError;
using Clock = std::chrono::steady_clock;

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

// real time: the updates' bookkeeping only; u_k is the peer's, whenever it comes
class PacedLaw : public control::ControllerLaw {
 public:
  explicit PacedLaw(int m) : zero_(control::Vector::Zero(m)) {}
  control::LawOutput Compute(std::int64_t, int, const control::Vector&, const control::InputLog&) const override {
    return {zero_, control::Vector()};
  }

 private:
  control::Vector zero_;
};

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::int64_t MonotonicNs(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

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
  w.pace = options.pace;
  w.duration_ns = core::SecondsToTicks(config.simulation.duration_s);
  expect_.session = RandomSession();
  welcome_ = wire::EncodeWelcome(expect_.session, w);
  tick_sent_.resize(static_cast<size_t>(d.sampling.N2 + 2));
  taken_.assign(tick_sent_.size(), -1);
}

bool ServeSession::Receive(Clock::duration timeout, wire::Message& msg) {
  network::Endpoint from;
  const long size = socket_.Receive(buffer_.data(), buffer_.size(), timeout, from);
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
    const long size = socket_.Receive(buffer_.data(), buffer_.size(), std::chrono::milliseconds(100), from);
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

void ServeSession::CheckPeer(std::int64_t k, Clock::time_point now) {
  if (stop_ && stop_->load()) throw NoCommand{k, true};
  if (now - last_heard_ >= Seconds(options_.silence_timeout_s)) {
    lost_reason_ = "silent for " + std::to_string(options_.silence_timeout_s) + " s";
    throw NoCommand{k, false};
  }
}

const wire::Command& ServeSession::Exchange(std::int64_t k) {
  const wire::Datagram tick = wire::EncodeTick(expect_.session, {k, k * core::SecondsToTicks(config_.design.sampling.period_s)});
  const Clock::time_point sent = Clock::now();
  Clock::time_point resend = sent;
  for (;;) {
    const Clock::time_point now = Clock::now();
    CheckPeer(k, now);
    if (now >= resend) {
      Send(tick);
      // well before the peer counts as silent
      resend = now + Seconds(std::min(options_.tick_resend_s, options_.silence_timeout_s / 4));
    }
    // at most 100 ms, so that a stop is prompt
    const Clock::duration wait = std::min({resend, last_heard_ + Seconds(options_.silence_timeout_s)}) - now;
    if (!Receive(std::clamp<Clock::duration>(wait, std::chrono::microseconds(100), std::chrono::milliseconds(100)), msg_)) {
      continue;
    }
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

bool ServeSession::WaitUntil(Tick t_ns, Pacer::Command& c) {
  if (!started_) {
    // the kernel's default 50 µs of slack on every wait would be lateness of its own
    prctl(PR_SET_TIMERSLACK, 1000UL);
    pacing_thread_.emplace(options_.rt_priority);
    scheduler_ = {{"policy", pacing_thread_->raised() ? "fifo" : "default"}, {"priority", pacing_thread_->priority()}};
    if (!pacing_thread_->why().empty()) scheduler_["refused"] = pacing_thread_->why();
    start_ = Clock::now(), started_ = true;
  }
  const Clock::time_point due = start_ + std::chrono::nanoseconds(t_ns);
  for (;;) {
    if (holding_) {
      // a command read after this event's instant comes after the event
      if (held_came_ > due) return Due(due);
      holding_ = false;
      c = held_;
      Taken(held_.k, held_came_, held_peer_sent_ns_);
      return true;
    }
    const Clock::time_point now = Clock::now();
    CheckPeer(last_update_k_ + 1, now);
    // a late event still takes what has come before it; over the last stretch before
    // the instant the socket is polled without sleeping
    const Clock::time_point until = std::min({due - Seconds(options_.spin_s),
                                              last_heard_ + Seconds(options_.silence_timeout_s),
                                              now + std::chrono::milliseconds(100)});
    const Clock::duration wait = std::max(Clock::duration::zero(), until - now);
    if (!Receive(wait, msg_)) {
      if (Clock::now() < due) continue;
      return Due(due);
    }
    Hold(Clock::now());
  }
}

bool ServeSession::Due(Clock::time_point due) {
  const double late_s = std::chrono::duration<double>(Clock::now() - due).count();
  lateness_s_.push_back(late_s);
  const bool overrun = late_s > options_.overrun_s;
  overruns_ += overrun;
  overrun_bursts_ += overrun && !last_was_overrun_;
  last_was_overrun_ = overrun;
  return false;
}

void ServeSession::Hold(Clock::time_point came) {
  if (msg_.type == wire::MessageType::kBye) {
    lost_reason_ = "said bye";
    throw NoCommand{last_update_k_ + 1, false};
  }
  if (msg_.type != wire::MessageType::kCommand) {
    ++dropped_.unexpected;
    return;
  }
  const wire::Command& m = msg_.command;
  const std::int64_t window = static_cast<std::int64_t>(tick_sent_.size()) - 1;
  const size_t slot = static_cast<size_t>(m.k % (window + 1));
  if (m.k > last_update_k_) {
    ++dropped_.outside_window;
    return;
  }
  if (m.k < std::max<std::int64_t>(0, last_update_k_ - window + 1) || taken_[slot] == m.k) {
    ++dropped_.stale;
    return;
  }
  taken_[slot] = m.k;
  holding_ = true;
  held_came_ = came;
  held_peer_sent_ns_ = m.peer_sent_ns;
  held_.k = m.k;
  held_.at_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(came - start_).count();
  held_.u = Eigen::Map<const Eigen::VectorXd>(m.u.data(), static_cast<Eigen::Index>(m.u.size()));
  held_.x_gain = Eigen::Map<const Eigen::VectorXd>(m.x_gain.data(), static_cast<Eigen::Index>(m.x_gain.size()));
}

void ServeSession::Taken(std::int64_t k, Clock::time_point came, std::int64_t peer_sent_ns) {
  last_command_k_ = std::max(last_command_k_, k);
  const Clock::time_point ticked = tick_sent_[static_cast<size_t>(k) % tick_sent_.size()];
  const double response_s = std::chrono::duration<double>(came - ticked).count();
  response_s_.push_back(response_s);
  // the peer's send time on this host's CLOCK_MONOTONIC, if it is a peer on this host
  const double path_s = 1e-9 * static_cast<double>(MonotonicNs(came) - peer_sent_ns);
  command_path_taken_ = peer_.IsLoopback() && path_s >= 0 && path_s <= response_s;
  if (command_path_taken_) command_path_s_.push_back(path_s);
}

void ServeSession::Refused(std::int64_t) {
  // the command just passed on was for a sample given up: not one of the run's commands
  ++dropped_.stale;
  response_s_.pop_back();
  if (command_path_taken_) command_path_s_.pop_back();
}

void ServeSession::OnUpdate(std::int64_t k, Tick s_ns) {
  last_update_k_ = k;
  tick_sent_[static_cast<size_t>(k) % tick_sent_.size()] = Clock::now();
  Send(wire::EncodeTick(expect_.session, {k, s_ns}));
}

void ServeSession::SendMeasurement(const SampleRecord& s, Tick arrival_ns) {
  out_.k = s.k;
  out_.s_ns = s.k * core::SecondsToTicks(config_.design.sampling.period_s);
  // lockstep: the run's own (simulated) instant; real time: this host's CLOCK_MONOTONIC
  out_.sent_ns = options_.pace == wire::Pace::kLockstep ? arrival_ns : MonotonicNs(Clock::now());
  out_.detected = s.detected;
  const Eigen::VectorXd& x = s.x_delivered();
  out_.x.assign(x.data(), x.data() + x.size());
  Send(wire::EncodeMeasurement(expect_.session, out_));
}

void ServeSession::Connect(RunOptions& options) {
  if (options_.pace == wire::Pace::kRealtime) {
    options.pacer = this;
    options.law = [m = static_cast<int>(expect_.m)](const LoopConfig&, const control::Design&) {
      return std::make_unique<PacedLaw>(m);
    };
  } else {
    options.law = [this](const LoopConfig&, const control::Design&) { return std::make_unique<PeerLaw>(*this); };
  }
  options.measurement_sink = [this](const SampleRecord& s, Tick arrival_ns) { SendMeasurement(s, arrival_ns); };
}

void ServeSession::Bye(RunStatus status) {
  const wire::Datagram bye = wire::EncodeBye(expect_.session, {static_cast<std::uint32_t>(status), last_command_k_});
  // twice: a lost bye costs the peer its timeout only
  Send(bye);
  Send(bye);
  pacing_thread_.reset();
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
  nlohmann::json j = {{"pace", options_.pace == wire::Pace::kLockstep ? "lockstep" : "realtime"},
          {"listen", local().ToString()},
          {"peer", peer_.ToString()},
          {"protocol_version", wire::kVersion},
          {"commands", response_s_.size()},
          {"last_command_k", last_command_k_},
          {"lost", lost_reason_.empty() ? nlohmann::json(nullptr) : nlohmann::json(lost_reason_)},
          {"peer_response_s", Quantiles(response_s_)},
          {"dropped", dropped}};
  if (options_.pace == wire::Pace::kRealtime) {
    j["lateness_s"] = Quantiles(lateness_s_);
    j["overruns"] = overruns_;
    j["overrun_bursts"] = overrun_bursts_;
    j["overrun_bound_s"] = options_.overrun_s;
    j["command_path_s"] = Quantiles(command_path_s_);
    j["scheduler"] = scheduler_;
  }
  return j;
}

}  // namespace twin::engine
