// Clean interrupts: SIGINT and SIGTERM set one process-wide flag that the closed loop
// and the bench check at every event and job, so a command stops at once, removes
// what it had started to write and exits 130 or 143 (128 + the signal). The handler
// resets itself: a second signal ends the process the default way.
#pragma once

#include <atomic>
#include <csignal>
#include <stdexcept>
#include <string>

namespace twin::core {

inline std::atomic<bool>& StopFlag() {
  static std::atomic<bool> flag{false};
  return flag;
}

inline std::atomic<int>& StopSignal() {
  static std::atomic<int> signal{0};
  return signal;
}

inline void InstallStopHandlers() {
  static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);
  struct sigaction action {};
  action.sa_handler = [](int signal) {
    StopSignal().store(signal);
    StopFlag().store(true);
  };
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// thrown once a command has cleaned up after a stop; the exit code is 128 + signal
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal) : std::runtime_error("interrupted by signal " + std::to_string(signal)), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

// throws Interrupted when a stop was asked for
inline void ThrowIfStopped() {
  if (StopFlag().load()) throw Interrupted(StopSignal().load());
}

}  // namespace twin::core
