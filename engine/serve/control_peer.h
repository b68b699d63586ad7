// `twin control`: a registered controller (control/controller.h) as a process of its
// own, the peer of `twin serve` over the protocol of network/wire.h. It keeps the
// measurements the twin sends (the newest and the one before it, as the loop's
// controller does; with the scene's reject_stale receiver an older one than the newest
// is dropped, which matters where a real network reorders), and answers each tick k
// with u_k from the newest measurement taken before s_k, and the state its gain acted
// on. A repeated tick is answered with the same command.
#pragma once

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/loop/loop_config.h"
#include "network/udp_socket.h"

namespace twin::engine {

class PeerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PeerOptions {
  network::Endpoint twin;
  std::string controller;  // a registered controller's name
  double timeout_s = 10;   // the twin silent this long (the handshake included): PeerError
};

struct PeerResult {
  std::int64_t commands = 0;  // ticks answered (repeats not counted)
  std::int64_t measurements = 0, stale_measurements = 0, dropped = 0;
  // receiver: accept_all: updates whose measurement came older than the inputs the
  // controller holds, which acted on the newest it had used instead
  std::int64_t too_old_measurements = 0;
  std::uint32_t status = 0;  // the twin's RunStatus from its bye
  std::int64_t last_k = -1;
  bool realtime = false;
  // real time, a twin on this host: each measurement's path, its sending to its arrival
  // here (both on CLOCK_MONOTONIC), s
  std::vector<double> measurement_path_s;
};

// Throws PeerError when the twin does not answer, serves a scene of other dimensions,
// Δ, N1 or N2 (naming both), or falls silent; core::Interrupted on a stop.
PeerResult RunControlPeer(const LoopConfig& config, const PeerOptions& options, const std::atomic<bool>* stop);

}  // namespace twin::engine
