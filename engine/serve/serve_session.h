// `twin serve`: the twin as the plant behind a UDP socket, the controller a peer process
// speaking the protocol of network/wire.h (docs/udp.md).
//
// Lockstep: the run is the closed loop of closed_loop.h with the peer as its law. Each
// measurement the emulated sensor→controller channel delivers (at ξ_k, the receiver's
// rule applied) leaves as a datagram; at each update s_k the twin sends the tick k and
// waits for the command k, which then crosses the emulated controller→actuator channel
// as a built-in controller's would. The peer's wall time never enters the simulation:
// with the built-in controller as the peer (`twin control`), samples.csv is twin run's.
//
// Real time: the run goes at wall-clock pace (closed_loop.h: Pacer), each event at its
// instant of CLOCK_MONOTONIC since the run's start (absolute waits in ppoll, the last
// spin_s polled without sleeping, the thread under SCHED_FIFO at rt_priority). The tick k
// leaves at s_k; the command k, whenever it comes, enters the emulated controller→actuator
// channel then, so the real path (tick, the peer's computation, command) adds to τca. A
// command later than s_{k+N2+1} is given up. Measurements carry their sending instant on
// the host's CLOCK_MONOTONIC, so that a peer on the same host measures the real
// sensor→controller path.
//
// Safety: the handshake pins the peer's address and port; every other datagram is
// dropped and counted by its reason (wire::Reject, another address, a command for
// another k, a type this side does not take). A peer silent for silence_timeout_s
// (no valid datagram) ends the run with status controller_lost.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/loop/closed_loop.h"
#include "engine/serve/real_time_thread.h"
#include "network/udp_socket.h"
#include "network/wire.h"

namespace twin::engine {

struct ServeOptions {
  network::Endpoint listen;
  network::wire::Pace pace = network::wire::Pace::kLockstep;
  double overrun_s = 1e-3;          // real time: an event later than this is an overrun
  double spin_s = 5e-4;             // real time: the last stretch before an event, polled without sleeping
  int rt_priority = 10;             // real time: the pacing thread's SCHED_FIFO priority (real_time_thread.h), 0 off
  bool allow_remote = false;        // without it, only a loopback address may be listened on
  double connect_timeout_s = 60;    // the wait for the peer's hello
  double silence_timeout_s = 10;    // a peer silent this long is lost
  double tick_resend_s = 0.5;       // a tick unanswered this long is sent again
};

// what the session dropped, by reason
struct DroppedDatagrams {
  std::array<std::int64_t, static_cast<size_t>(network::wire::Reject::kCount)> malformed{};
  std::int64_t other_peer = 0;      // not from the pinned address and port
  std::int64_t stale = 0;           // a command for a k already answered
  std::int64_t outside_window = 0;  // a command for a k not yet asked
  std::int64_t unexpected = 0;      // a type the twin does not take from a peer
  std::int64_t total() const;
};

class ServeSession : public Pacer {
 public:
  // binds the socket; throws network::UdpError (a remote address without allow_remote too)
  ServeSession(const LoopConfig& config, const ServeOptions& options);
  network::Endpoint local() const { return socket_.local(); }
  // waits for a hello, pins its sender, answers with the welcome; throws UdpError when
  // none comes within connect_timeout_s, core::Interrupted on a stop
  void AwaitPeer(const std::atomic<bool>* stop);
  network::Endpoint peer() const { return peer_; }
  // the run's law and measurement sink through this session
  void Connect(RunOptions& options);
  // tells the peer the run is over (its status and the last k)
  void Bye(RunStatus status);
  const DroppedDatagrams& dropped() const { return dropped_; }
  std::int64_t last_command_k() const { return last_command_k_; }
  // summary.json's `serve` section
  nlohmann::json Summary() const;

  // lockstep: the command for update k (u_k and, when the peer sends it, the state the
  // gain acted on); throws NoCommand when the peer falls silent or leaves, or a stop is
  // asked for
  const network::wire::Command& Exchange(std::int64_t k);
  // real time (Pacer)
  bool WaitUntil(Tick t_ns, Pacer::Command& c) override;
  void OnUpdate(std::int64_t k, Tick s_ns) override;
  void Refused(std::int64_t k) override;

 private:
  using Clock = std::chrono::steady_clock;
  // the next valid datagram from the peer within `timeout`: its decoded message, or false
  bool Receive(Clock::duration timeout, network::wire::Message& msg);
  // throws NoCommand (at k) on a stop or a silent peer
  void CheckPeer(std::int64_t k, Clock::time_point now);
  // real time: the event at `due` is due (its lateness recorded): false
  bool Due(Clock::time_point due);
  // real time: the datagram just read, a command for a k in the window, held until the
  // event it came before; anything else counted (a bye throws NoCommand)
  void Hold(Clock::time_point came);
  // real time: a held command handed to the loop: its response time and path
  void Taken(std::int64_t k, Clock::time_point came, std::int64_t peer_sent_ns);
  void Send(const network::wire::Datagram& d) const { socket_.SendTo(peer_, d.data(), d.size()); }
  void SendMeasurement(const SampleRecord& s, Tick arrival_ns);

  const LoopConfig& config_;
  ServeOptions options_;
  network::UdpSocket socket_;
  network::Endpoint peer_;
  network::wire::Expect expect_;
  network::wire::Datagram welcome_;
  const std::atomic<bool>* stop_ = nullptr;
  std::array<std::uint8_t, network::wire::kMaxDatagramBytes> buffer_{};
  network::wire::Message msg_;
  network::wire::MeasurementMsg out_;
  Clock::time_point last_heard_;
  std::int64_t last_command_k_ = -1;
  std::string lost_reason_;
  std::vector<double> response_s_;  // wall time from each tick's first sending to its command
  DroppedDatagrams dropped_;
  // real time: the run's start, the updates' ticks (a ring over the commands' window),
  // each event's lateness, and each command's path when the peer's clock is this host's
  Clock::time_point start_;
  bool started_ = false;
  std::optional<RealTimeThread> pacing_thread_;  // from the first wait to the bye
  nlohmann::json scheduler_;                     // the pacing thread's policy
  std::int64_t last_update_k_ = -1;
  std::vector<Clock::time_point> tick_sent_;
  std::vector<std::int64_t> taken_;  // the k whose command came, by k mod the window
  bool command_path_taken_ = false;
  Pacer::Command held_;
  bool holding_ = false;
  Clock::time_point held_came_;
  std::int64_t held_peer_sent_ns_ = 0;
  std::vector<double> lateness_s_, command_path_s_;
  std::int64_t overruns_ = 0;
  // runs of consecutive overruns: one late wake-up makes the events queued behind it late too
  std::int64_t overrun_bursts_ = 0;
  bool last_was_overrun_ = false;
};

}  // namespace twin::engine
